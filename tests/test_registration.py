"""``import sumo_acc`` registers the environments without importing gymnasium.

docs/environments.md, "Registration".

Each case runs in a fresh interpreter: what is imported first is the point.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from sumo_acc._registration import _ENVS, EPISODE_STEPS

CHECK_REGISTERED = (
    "import gymnasium as gym\n"
    f"ids = {sorted(_ENVS)!r}\n"
    "assert all(i in gym.registry for i in ids), sorted(gym.registry)\n"
    f"assert all(gym.spec(i).max_episode_steps == {EPISODE_STEPS} for i in ids)\n"
    "env = gym.make('sumo_acc/CarFollowing-v0')\n"
    "obs, info = env.reset(seed=0)\n"
    "assert obs.shape == (3,)\n"
    "from sumo_acc._registration import _GymnasiumHook\n"
    "assert not any(isinstance(f, _GymnasiumHook) for f in sys.meta_path)\n"
    "assert type(gym.__loader__).__name__ == 'SourceFileLoader', gym.__loader__\n"
    "assert gym.__spec__.loader is gym.__loader__\n"
)


def _run(code: str) -> None:
    proc = subprocess.run(
        [sys.executable, "-c", "import sys\n" + code], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr


@pytest.mark.parametrize(
    "first",
    [
        "import sumo_acc\nassert 'gymnasium' not in sys.modules\n",
        "import gymnasium\nimport sumo_acc\n",
        "import sumo_acc\nimport gymnasium.spaces\n",  # a submodule imports the package first
        "import sumo_acc\nfrom gymnasium.envs.registration import registry\n",
        "import sumo_acc.envs.com_env\n",  # the env module imports gymnasium itself
    ],
    ids=["sumo_acc-first", "gymnasium-first", "submodule", "registry", "env-module"],
)
def test_environments_registered_in_any_import_order(first):
    _run(first + CHECK_REGISTERED)


def test_the_hook_is_installed_once_and_only_while_gymnasium_is_not_loaded():
    _run(
        "import sumo_acc\n"
        "from sumo_acc._registration import _GymnasiumHook, register_on_gymnasium_import\n"
        "register_on_gymnasium_import(); register_on_gymnasium_import()\n"
        "assert sum(isinstance(f, _GymnasiumHook) for f in sys.meta_path) == 1\n"
        "import json\n"  # other imports pass through untouched
        "assert 'gymnasium' not in sys.modules\n" + CHECK_REGISTERED
    )


def test_no_gymnasium_installed_leaves_the_import_error_to_the_importer():
    # A finder that hides gymnasium stands in for an environment without it.
    _run(
        "class Hide:\n"
        "    def find_spec(self, name, path, target=None):\n"
        "        if name == 'gymnasium':\n"
        "            raise ModuleNotFoundError(\"No module named 'gymnasium'\", name=name)\n"
        "import sumo_acc\n"
        "from sumo_acc._registration import _GymnasiumHook\n"
        "assert isinstance(sys.meta_path[0], _GymnasiumHook)\n"
        "sys.meta_path.insert(1, Hide())\n"  # behind the hook: the hook's own search fails
        "try:\n"
        "    import gymnasium\n"
        "except ModuleNotFoundError as exc:\n"
        "    assert exc.name == 'gymnasium'\n"
        "else:\n"
        "    raise AssertionError('imported')\n"
        "assert not any(isinstance(f, _GymnasiumHook) for f in sys.meta_path)\n"
    )
