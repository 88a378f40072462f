# Bad input raises ValueError with the message `syncseg` prints: the same key, value and
# allowed range, the Python keyword standing where the CLI names its flag. Each function
# reads its keywords through its subcommand's scene schema (closed_forms: windows-map's).
import pytest

import syncseg


def assert_same_message(raised, done, keyword):
    """The ValueError's text is the CLI's stderr line, the keyword standing where the CLI names its flag."""
    assert done.returncode == 2
    cli_origin, cli_text = done.stderr.strip().split(": ", 1)
    ours_origin, ours_text = str(raised.value).split(": ", 1)
    assert ours_text == cli_text
    assert ours_origin == keyword and cli_origin.startswith("--")


# Each case: the keyword and its value, then the CLI's flag and its value (a wrong type is
# a value the flag's key does not take: a word for a number, 1.5 for an integer).
@pytest.mark.parametrize("keyword, value, flag, flag_value", [
    ("H", -1, "--H", -1), ("eps", 1.5, "--eps", 1.5), ("f", 0, "--f", 0), ("g", -980, "--g", -980),
    ("H", "abc", "--H", "abc"), ("eps", "x", "--eps", "x")])
def test_window_value_error_is_the_cli_message(cli, keyword, value, flag, flag_value):
    with pytest.raises(ValueError) as raised:
        syncseg.window(**{keyword: value}, attractor=False)
    assert_same_message(raised, cli("window", "-q", "--no-attractor", flag, flag_value, check=False), keyword)


@pytest.mark.parametrize("keyword, value, flag, flag_value", [
    ("gamma", -1, "--gamma", -1), ("eps", 1.0, "--eps", 1.0), ("H", "abc", "--H", "abc"),
    ("grid", 1.5, "--grid", 1.5), ("grid", 3, "--grid", 3)])
def test_orbit_value_error_is_the_cli_message(cli, keyword, value, flag, flag_value):
    arguments = {"gamma": 0.1, keyword: value}
    with pytest.raises(ValueError) as raised:
        syncseg.orbit(**arguments)
    gamma = ["--gamma", 0.1] if keyword != "gamma" else []
    assert_same_message(raised, cli("orbit", *gamma, flag, flag_value, check=False), keyword)


@pytest.mark.parametrize("keyword, value, flag, flag_value", [
    ("H", -1, "--H", -1), ("eps", [1.5], "--eps", 1.5), ("values", [50.0, "abc"], "--values", "50,abc"),
    ("values", [-50.0], "--values", -50), ("axis", "colour", "--axis", "colour"), ("H", "abc", "--H", "abc")])
def test_window_map_value_error_is_the_cli_message(cli, keyword, value, flag, flag_value):
    arguments = {"values": [50.0], "eps": [0.5], "species": ["A"], keyword: value}
    with pytest.raises(ValueError) as raised:
        syncseg.window_map(**arguments)
    flags = ["--values", 50] if keyword != "values" else []
    assert_same_message(raised, cli("windows-map", "-q", *flags, flag, flag_value, check=False), keyword)


@pytest.mark.parametrize("keyword, value, flag, flag_value", [
    ("eps", 1.0, "--eps", 1.0), ("H", -1, "--H", -1), ("H", "abc", "--H", "abc"), ("eps", "x", "--eps", "x")])
def test_closed_forms_value_error_is_the_windows_map_message(cli, keyword, value, flag, flag_value):
    with pytest.raises(ValueError) as raised:
        syncseg.closed_forms(**{keyword: value})
    assert_same_message(raised, cli("windows-map", "-q", "--values", 50, flag, flag_value, check=False), keyword)


@pytest.mark.parametrize("keyword, value, flag, flag_value", [
    ("gamma", -1, "--gamma", -1), ("eps", [1.5], "--eps", 1.5), ("beads", 0, "--beads", 0),
    ("beads", 1.5, "--beads", 1.5), ("recorded_periods", "ten", "--periods", "ten"),
    ("initial_speed", -1, "--speed", -1), ("samples_per_period", -3, "--samples", -3)])
def test_bounce_value_error_is_the_cli_message(cli, keyword, value, flag, flag_value):
    with pytest.raises(ValueError) as raised:
        syncseg.bounce(**{keyword: value})
    assert_same_message(raised, cli("bounce", "-q", flag, flag_value, check=False), keyword)


@pytest.mark.parametrize("keyword, value, flag, flag_value", [
    ("gamma", -1, "--gamma", -1), ("gamma", "abc", "--gamma", "abc"), ("seed", 1.5, "--seed", 1.5),
    ("seed", -2, "--seed", -2)])
def test_simulation_keyword_error_is_the_cli_flag_message(cli, keyword, value, flag, flag_value):
    with pytest.raises(ValueError) as raised:
        syncseg.Simulation(**{keyword: value})
    assert_same_message(raised, cli("simulate", "-q", flag, flag_value, check=False), keyword)


# Keywords for keys no flag sets: the message of a scene file setting that key, after its
# origin (the file's line there, the keyword here).
@pytest.mark.parametrize("keywords, scene_text", [
    ({"box": -3}, "[system]\nbox = -3\n"), ({"H": 2}, "[system]\nH = 2\n"),
    ({"g": -980}, "[system]\ngravity = -980\n"), ({"box": 3.5}, "[system]\nbox = 3.5\n"),
    ({"eps": [0.5, 1.5]}, "[species.B]\nrestitution = 1.5\n"),
    ({"beads": [10, -1]}, "[species.A]\nbeads = 10\n[species.B]\nbeads = -1\n"),
    ({"pairs": [[0.5, 1.7], [1.7, 0.8]]}, "[pairs]\nAB = 1.7\n"),
    ({"species": ["A"], "beads": [200], "box": 10}, "[species.A]\nbeads = 200\n[system]\nbox = 10\n")])
def test_simulation_keyword_error_is_the_scene_files_message(cli, tmp_path, keywords, scene_text):
    scene = tmp_path / "bad.toml"
    scene.write_text(scene_text)
    with pytest.raises(ValueError) as raised:
        syncseg.Simulation(**keywords)
    done = cli("simulate", scene, "-q", check=False)
    assert done.returncode == 2
    assert str(raised.value).split(": ", 1)[1] == done.stderr.strip().split(": ", 1)[1]
    assert str(raised.value).split(": ", 1)[0] in keywords


def test_simulation_keywords_are_the_scene_it_stands_for(tmp_path):
    """Simulation(**keywords) is the keyword-free run of the scene with those keys: same state after a run."""
    scene = tmp_path / "same.toml"
    scene.write_text("[system]\nbox = 12\nH = 0.6\nseed = 3\n[drive]\namplitude = 0.12\n"
                     "[species.A]\nbeads = 40\nrestitution = 0.6\n[species.B]\nbeads = 30\n[pairs]\nAB = 0.65\n")
    from_scene = syncseg.Simulation(syncseg.load_scene(str(scene)))
    from_keywords = syncseg.Simulation(beads=[40, 30], eps=[0.6, 0.8], pairs=[[0.6, 0.65], [0.65, 0.8]],
                                       box=12, H=0.6, seed=3, gamma=0.12)
    for sim in (from_scene, from_keywords):
        sim.run_until(0.2)
    a, b = from_scene.state(), from_keywords.state()
    assert from_scene.counters == from_keywords.counters
    for key in a:
        assert (a[key] == b[key]).all() if hasattr(a[key], "all") else a[key] == b[key]


def test_simulation_pairs_must_be_one_restitution_per_pair():
    with pytest.raises(ValueError, match=r"pairs\[0\]\[1\] = 0.7 and pairs\[1\]\[0\] = 0.6: allowed a symmetric"):
        syncseg.Simulation(pairs=[[0.5, 0.7], [0.6, 0.8]])
    with pytest.raises(ValueError, match="species = 2 names, beads = 3 values: allowed one per species"):
        syncseg.Simulation(beads=[1, 2, 3])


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
    with pytest.raises(ValueError, match="species = 2 names, eps = 1 values"):
        syncseg.bounce(eps=[0.5], species=["A", "B"])
    with pytest.raises(ValueError):
        syncseg.Simulation(beads=[10, 10], eps=[0.5, 1.5], box=10)
    with pytest.raises(ValueError, match="observer"):
        syncseg.Simulation(beads=[10, 10], box=10).add_observer("nothing")
