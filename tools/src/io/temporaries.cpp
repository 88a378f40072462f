#include "syncseg/tools/io/temporaries.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>

namespace syncseg::tools {

TemporaryOwner temporary_owner(std::string_view name) noexcept {
  constexpr std::string_view kMark = ".tmp-";
  const auto at = name.rfind(kMark);
  if (name.empty() || name[0] != '.' || at == std::string_view::npos) return TemporaryOwner::NotATemporary;
  const std::string_view digits = name.substr(at + kMark.size());
  pid_t pid = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size() || pid <= 0)
    return TemporaryOwner::NotATemporary;
  if (pid == ::getpid()) return TemporaryOwner::ThisProcess;
  if (::kill(pid, 0) == 0) return TemporaryOwner::Running;
  return errno == ESRCH ? TemporaryOwner::Gone : TemporaryOwner::Running;  // EPERM: someone else's, alive
}

}  // namespace syncseg::tools
