// StopSignals (cli/signals.hpp): SIGTERM, SIGINT and SIGHUP are recorded, not fatal, while
// it is in force; a second one ends the process with that signal; the dispositions before
// are restored at its end.

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "syncseg/tools/cli/signals.hpp"

using namespace syncseg::tools;

TEST_CASE("stop signals: the first is recorded, the process goes on, and the old disposition comes back") {
  struct sigaction before {};
  ::sigaction(SIGHUP, nullptr, &before);
  {
    const StopSignals signals;
    CHECK(stop_signal() == 0);
    ::raise(SIGHUP);  // delivered before raise returns (to this thread, unblocked)
    CHECK(stop_signal() == SIGHUP);
    CHECK(stop_signal_flag().load() == SIGHUP);
  }
  struct sigaction after {};
  ::sigaction(SIGHUP, nullptr, &after);
  CHECK(after.sa_handler == before.sa_handler);
  CHECK(signal_name(SIGTERM) == "SIGTERM");
  CHECK(signal_name(SIGINT) == "SIGINT");
  CHECK(signal_name(SIGHUP) == "SIGHUP");
}

TEST_CASE("stop signals: a second signal ends the process with it") {
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const StopSignals signals;
    ::raise(SIGTERM);
    if (stop_signal() != SIGTERM) ::_exit(3);
    ::raise(SIGINT);  // ends here
    ::_exit(4);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGINT);
}
