# Bad input raises ValueError with the message `syncseg` prints: the same key, value and
# allowed range, the Python keyword standing where the CLI names its flag.
import pytest

import syncseg


@pytest.mark.parametrize("keyword, flag, value", [("H", "--H", -1), ("eps", "--eps", 1.5), ("f", "--f", 0),
                                                   ("g", "--g", -980)])
def test_window_value_error_is_the_cli_message(cli, keyword, flag, value):
    with pytest.raises(ValueError) as raised:
        syncseg.window(**{keyword: value}, attractor=False)
    done = cli("window", "-q", "--no-attractor", flag, value, check=False)
    assert done.returncode == 2
    cli_origin, cli_text = done.stderr.strip().split(": ", 1)
    ours_origin, ours_text = str(raised.value).split(": ", 1)
    assert ours_text == cli_text
    assert ours_origin == keyword and cli_origin.lstrip("-") in (keyword, "frequency")


def test_a_bad_scene_is_the_cli_message(cli, tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text("[system]\nbeads = 100\nbox = -3.0\n")
    with pytest.raises(ValueError) as raised:
        syncseg.load_scene(str(scene))
    done = cli("simulate", scene, "-q", check=False)
    assert done.returncode == 2
    assert str(raised.value) == done.stderr.strip()


def test_library_parameter_errors_name_the_parameter():
    with pytest.raises(ValueError, match="restitution"):
        syncseg.closed_forms(eps=1.0)
    with pytest.raises(ValueError, match="axis"):
        syncseg.window_map([50.0], axis="colour")
    with pytest.raises(ValueError):
        syncseg.Simulation(beads=[10, 10], eps=[0.5, 1.5], box=10)
    with pytest.raises(ValueError, match="observer"):
        syncseg.Simulation(beads=[10, 10], box=10).add_observer("nothing")
