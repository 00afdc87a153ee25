"""PamArmEnv's class docstring follows Gymnasium's template and documents every keyword argument
(the fields of EnvConfig) with its true default."""

import ast
import dataclasses
import inspect
import re

import numpy as np

from pam_gym.envs import PamArmEnv
from pam_gym.envs import observation as ob
from pam_gym.envs.config import EnvConfig

SECTIONS = (
    "Description",
    "Action Space",
    "Observation Space",
    "Rewards",
    "Starting State",
    "Episode End",
    "Arguments",
    "Version History",
)
DOC = inspect.getdoc(PamArmEnv) or ""


def _sections(doc):
    """{title: body} of the ``## Title`` sections, in order."""
    parts = re.split(r"^## +(.+?)\s*$", doc, flags=re.MULTILINE)
    return dict(zip(parts[1::2], parts[2::2]))


def _documented_arguments():
    """[(name, default)] of the ``name=default`` items of the Arguments section, in order."""
    body = _sections(DOC)["Arguments"]
    items = re.findall(r"``([A-Za-z_]\w*)=([^`]+)``", body)
    return [(name, ast.literal_eval(default)) for name, default in items]


def _dataclass_default(f):
    if f.default is not dataclasses.MISSING:
        return f.default
    assert f.default_factory is not dataclasses.MISSING, f"EnvConfig.{f.name} has no default"
    return f.default_factory()


def test_template_sections_present_in_order():
    titles = list(_sections(DOC))
    for title in SECTIONS:
        assert title in titles, f"missing section ## {title}"
        assert _sections(DOC)[title].strip(), f"empty section ## {title}"
    assert [t for t in titles if t in SECTIONS] == list(SECTIONS)


def test_arguments_list_exactly_the_config_fields():
    names = [name for name, _ in _documented_arguments()]
    fields = [f.name for f in dataclasses.fields(EnvConfig)]
    assert len(names) == len(set(names)), f"documented twice: {sorted({n for n in names if names.count(n) > 1})}"
    assert set(names) == set(fields), (
        f"undocumented: {sorted(set(fields) - set(names))}; not a kwarg: {sorted(set(names) - set(fields))}"
    )


def test_documented_defaults_are_the_dataclass_defaults():
    defaults = {f.name: _dataclass_default(f) for f in dataclasses.fields(EnvConfig)}
    for name, documented in _documented_arguments():
        true = defaults[name]
        assert type(documented) is type(true) and documented == true, (
            f"{name}: documented {documented!r}, EnvConfig default {true!r}"
        )


def test_documented_defaults_build_the_default_config():
    documented = dict(_documented_arguments())
    assert EnvConfig(**documented) == EnvConfig()
    assert EnvConfig.from_kwargs(**documented) == EnvConfig()


def test_observation_table_matches_the_layout():
    body = _sections(DOC)["Observation Space"]
    default_size = ob.obs_size(len(EnvConfig().lookahead_steps))
    assert f"so {default_size})" in body
    assert PamArmEnv().observation_space.shape == (default_size,)
    assert f"Box(-{ob.OBS_BOUND:g}, {ob.OBS_BOUND:g}" in body
    rows = dict(re.findall(r"^\|\s*([\d\-.]+|last)\s*\|\s*(.+?)\s*\|", body, flags=re.MULTILINE))
    assert rows["0-1"].startswith("joint angles") and rows["10-13"].startswith("pressures")
    assert ob.PRESSURES == slice(10, 14) and ob.ANGLES == slice(0, 2)
    assert rows["14-15"].startswith("fine tracking errors") and ob.FINE_ERRORS == slice(14, 16)
    assert ob.LOOKAHEAD_START == 16 and "16-.." in rows


def test_action_space_section_names_both_modes():
    body = _sections(DOC)["Action Space"]
    assert "MultiBinary(8)" in body and "Box(-1, 1, (2,), float32)" in body
    assert "[in_A, out_A, in_B, out_B, in_C, out_C, in_D, out_D]" in body
    assert np.all(PamArmEnv(control="pressure").action_space.high == 1.0)


def test_rewards_section_lists_every_term_with_its_default_weight():
    body = _sections(DOC)["Rewards"]
    documented = {term: float(w) for term, w in re.findall(r"``(\w+)`` \[([\d.eE+-]+)\]", body)}
    assert documented == dict(EnvConfig().reward_weights)
