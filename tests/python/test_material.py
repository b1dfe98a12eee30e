"""demcal.Material: the material files of docs/materials.md from Python."""
import tomllib

import pytest

import demcal


def test_version_is_the_command_s(demcal_command):
    assert demcal_command("--version").stdout.split() == ["demcal", demcal.__version__]


def test_read_and_write_round_trip(source, tmp_path):
    m = demcal.read_material(source / "data/materials/li2022.toml")
    assert m.name == "li2022"
    out = tmp_path / "m.toml"
    m.write(out, header="written by the test")
    again = demcal.read_material(out)
    assert again == m
    assert again.to_toml() == m.to_toml()
    assert out.read_text().startswith("# written by the test\n")


def test_keyword_arguments_give_the_file_s_material(source):
    path = source / "data/materials/li2022.toml"
    with open(path, "rb") as f:
        keys = tomllib.load(f)
    assert demcal.material(**keys) == demcal.read_material(path)
    # One value changed is another material.
    keys["contact"]["friction"] = 0.5
    assert demcal.material(**keys) != demcal.read_material(path)


def test_a_wrong_key_names_the_key(source):
    with open(source / "data/materials/li2022.toml", "rb") as f:
        keys = tomllib.load(f)
    keys["contact"]["frictoin"] = 0.3
    with pytest.raises(demcal.ConfigError) as err:
        demcal.material(**keys)
    assert err.value.key == "contact.frictoin"
    assert "contact.frictoin" in str(err.value)
    assert isinstance(err.value, ValueError)


def test_an_out_of_range_value_is_an_error(source):
    text = (source / "data/materials/li2022.toml").read_text()
    bad = text.replace("friction = 0.3", "friction = -0.3", 1)
    assert bad != text
    with pytest.raises(demcal.ConfigError) as err:
        demcal.parse_material(bad, "bad.toml")
    assert err.value.file == "bad.toml"
    assert err.value.key == "contact.friction"
    assert err.value.line > 0


def test_a_value_that_is_not_toml_is_a_type_error():
    with pytest.raises(TypeError, match="name"):
        demcal.material(name=object())
