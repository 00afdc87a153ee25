"""numba's on-disk cache stays honest: editing a module that a cached kernel inlines or reads constants
from (not the kernel's own file) still gives fresh machine code (pam_gym/jit.py)."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pam_gym

SOURCE = Path(pam_gym.__file__).resolve().parent
PROBE = """
import numpy as np, pam_gym
from pam_gym.envs import PamArmEnv
env = PamArmEnv()
env.reset(seed=0)
a = np.zeros(8, dtype=np.int8); a[0] = 1  # fill A: the elbow starts to move
for _ in range(3):
    obs, *_ = env.step(a)
print(repr(float(obs[3])), pam_gym.__file__)
"""


def _probe(root: Path) -> tuple[float, str]:
    out = subprocess.run(
        [sys.executable, "-c", PROBE],
        cwd=root,
        env={"PYTHONPATH": str(root), "PATH": ""},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    value, where = out.stdout.split()
    return float(value), where


def test_editing_a_constant_in_another_module_recompiles_the_kernels_that_use_it(tmp_path):
    for name in ("pam_gym", "agents"):
        shutil.copytree(SOURCE.parent / name, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__"))
    first, where = _probe(tmp_path)
    assert where.startswith(str(tmp_path))  # the copy, not the installed package
    assert list((tmp_path / "pam_gym" / "envs" / "__pycache__").glob("features.*.nbi"))  # cached
    assert _probe(tmp_path)[0] == first  # from the cache, unchanged
    obs_py = tmp_path / "pam_gym" / "envs" / "observation.py"
    text, n = re.subn(r"^OMEGA_SCALE_RAD_S = .*$", "OMEGA_SCALE_RAD_S = 1.0e3", obs_py.read_text(), flags=re.M)
    assert n == 1
    obs_py.write_text(text)  # features.py itself is untouched: numba alone would keep its cached kernel
    second, _ = _probe(tmp_path)
    assert first != 0.0 and second != first
    assert abs(second) < abs(first)  # the rate is now divided by 1000 rad/s


def test_the_hot_kernels_run_without_numbas_reference_counting():
    """The integrator's and the features' kernels compile with numba's runtime off (pam_gym/jit.py):
    with it on, every array handed to an inlined helper costs an atomic increment and decrement, which
    made the integrator ~1.4x slower. A kernel moved to another decorator would silently lose that."""
    from pam_gym.envs import actions, control_step, features
    from pam_gym.sim import gas, integrator

    hot = [
        integrator.step_serial,
        integrator.step_parallel,
        integrator.rk4_substep,
        features.compute_features,
        features.compute_features_parallel,
        features.count_toggles,
        actions.pressure_commands,
        actions.check_actions,
        control_step.control_step,
        control_step.delay_line,
        gas.pressures_of,
    ]
    with_runtime = [k.__name__ for k in hot if k.targetoptions.get("_nrt", True)]
    assert not with_runtime, f"kernels compiled with numba's reference counting: {with_runtime}"
