"""The DRL controller: a trained stable-baselines3 actor behind the controller protocol.

docs/formulation.md section 3: the policy maps the ACC state [e [m], e_v [m/s], a [m/s^2]] to u. The
deterministic actor runs as numpy affine layers (observation scaling and the eval-mode batch norm
folded in), so one action costs a few microseconds and no torch call.

Two files per agent: ``NAME.zip`` (SB3's, for training and as the source of truth) and
``NAME.npz`` beside it, the numpy actor's exact parameters plus the SHA-256 of the zip they came
from. Loading reads the npz when it belongs to the zip (no torch, no SB3: milliseconds); otherwise
the zip is read with SB3's own ``load_from_zip_file``, its policy rebuilt from the saved class and
keyword arguments, and the actor copied into numpy (seconds: torch and SB3 load). Training and
``scripts/ship_agent.py`` write the npz with the zip (:func:`save_numpy_actor`). Actions are
deterministic; a policy producing NaN/inf returns it unchanged and the control loop reports
``nonfinite_action`` without applying it.
"""

from __future__ import annotations

import hashlib
import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.controllers.modes import ModeSwitch, modes_on
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import atomic_write
from sumo_acc.observation import Observation, ObservationBatch
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.rl import agents
from sumo_acc.rl.config import MAX_OBS_COMMANDS

DEFAULT_AGENT = f"{agents.DEFAULT_AGENT}.zip"  # in agents/; chosen in sumo_acc/rl/agents.py
OBS_DIM = 3  # [e, e_v, a]; an agent may see the last K commands after them (docs/rl.md)


def default_agent_path() -> Path:
    """The shipped agent."""
    return data_dir("agents") / DEFAULT_AGENT


def metadata_path(agent: Path) -> Path:
    """The JSON beside an agent zip."""
    return Path(agent).with_suffix(".json")


def actor_path(agent: Path) -> Path:
    """The numpy actor (``.npz``) beside an agent zip."""
    return Path(agent).with_suffix(".npz")


@dataclass(frozen=True)
class NumpyActor:
    """A deterministic MLP actor as numpy affine layers: obs (n, 3) -> action in [-1, 1]."""

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    activations: tuple[str, ...]  # after each affine layer: "relu", "tanh" or "none"
    # a pinned actor's output stage tanh(D(z) + offset): (dead_zone, leak, offset), or None
    output: tuple[float, float, float] | None = None

    def _output(self, x: np.ndarray) -> np.ndarray:
        if self.output is None:
            return x
        dead_zone, leak, offset = self.output
        if dead_zone > 0:
            x = x - (1.0 - leak) * np.clip(x, -dead_zone, dead_zone)
        return np.tanh(x + offset)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Actions for a batch (or one) of observations."""
        x = np.asarray(obs, dtype=np.float64)
        for w, b, act in zip(self.weights, self.biases, self.activations, strict=True):
            x = x @ w.T + b
            if act == "relu":
                x = np.maximum(x, 0.0)
            elif act == "tanh":
                x = np.tanh(x)
        return self._output(x)

    def single(self, state: np.ndarray) -> float:
        """Action for one observation (matrix-vector products, no batch axis)."""
        x = np.asarray(state, dtype=np.float64).reshape(-1)
        for w, b, act in zip(self.weights, self.biases, self.activations, strict=True):
            x = w @ x + b
            if act == "relu":
                np.maximum(x, 0.0, out=x)
            elif act == "tanh":
                np.tanh(x, out=x)
        return float(self._output(x)[0])


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _actor_arrays(actor: NumpyActor, zip_sha256: str) -> dict[str, np.ndarray]:
    arrays: dict[str, np.ndarray] = {
        "activations": np.array(actor.activations, dtype=str),
        "output": np.array(actor.output if actor.output is not None else [], dtype=float),
        "zip_sha256": np.array(zip_sha256, dtype=str),
    }
    for i, (w, b) in enumerate(zip(actor.weights, actor.biases, strict=True)):
        arrays[f"w{i}"], arrays[f"b{i}"] = w, b
    return arrays


def write_numpy_actor(actor: NumpyActor, agent: Path) -> Path:
    """Write ``actor`` as the npz beside ``agent`` (the zip it was copied from); return its path."""
    agent = Path(agent)
    arrays = _actor_arrays(actor, _sha256(agent))
    path = actor_path(agent)
    atomic_write(path, lambda tmp: np.savez(tmp, allow_pickle=False, **arrays))
    return path


def save_numpy_actor(policy: Any, agent: Path) -> Path:
    """Copy an SB3 policy's actor into numpy and write it beside the zip ``agent`` just saved."""
    return write_numpy_actor(numpy_actor(policy), agent)


def read_numpy_actor(agent: Path) -> NumpyActor | None:
    """The numpy actor stored beside ``agent``, or None if there is none or it is another zip's."""
    path = actor_path(agent)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            if str(data["zip_sha256"]) != _sha256(agent):
                return None  # the zip was replaced after the npz was written: rebuild from it
            n = len(data["activations"])
            output = tuple(float(v) for v in data["output"])
            return NumpyActor(
                tuple(np.array(data[f"w{i}"], dtype=np.float64) for i in range(n)),
                tuple(np.array(data[f"b{i}"], dtype=np.float64) for i in range(n)),
                tuple(str(a) for a in data["activations"]),
                (output[0], output[1], output[2]) if output else None,
            )
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
        raise UserInputError(f"agent actor file {path} is not readable ({exc})") from None


def load_actor(agent: Path) -> NumpyActor:
    """The agent's numpy actor: from the npz beside the zip if it matches, else from the zip."""
    agent = Path(agent)
    if not agent.is_file():
        raise UserInputError(f"agent file {agent} not found")
    actor = read_numpy_actor(agent)
    return actor if actor is not None else numpy_actor(load_policy(agent))


def _module_layers(actor: Any) -> list[Any]:
    from torch import nn

    if hasattr(actor, "latent_pi"):  # SAC: latent_pi, mu, then tanh squashing
        return [*actor.latent_pi, actor.mu, nn.Tanh()]
    if hasattr(actor.mu, "inner"):  # PinnedMLP: offset folded in by numpy_actor
        return list(actor.mu.inner)
    return list(actor.mu)  # DDPG/TD3 (SB3 Actor or BNTD3Policy)


def numpy_actor(policy: Any) -> NumpyActor:
    """Copy an SB3 DDPG/TD3/SAC policy's deterministic actor into a :class:`NumpyActor`."""
    from torch import nn

    actor = policy.actor
    actor.eval()
    fe = actor.features_extractor
    if hasattr(fe, "inv_scale"):
        in_scale = fe.inv_scale.detach().double().numpy()
    elif isinstance(fe, nn.Flatten) or type(fe).__name__ == "FlattenExtractor":
        in_scale = np.ones(OBS_DIM)
    else:
        raise UserInputError(f"agent has an unsupported features extractor {type(fe).__name__}")
    weights: list[np.ndarray] = []
    biases: list[np.ndarray] = []
    acts: list[str] = []
    for layer in _module_layers(actor):
        if isinstance(layer, nn.Linear):
            w = layer.weight.detach().double().numpy().copy()
            b = layer.bias.detach().double().numpy().copy()
            if not weights:
                w = w * in_scale[None, :]
            weights.append(w)
            biases.append(b)
            acts.append("none")
        elif isinstance(layer, nn.BatchNorm1d) and weights and acts[-1] == "none":
            g = layer.weight.detach().double().numpy()
            beta = layer.bias.detach().double().numpy()
            assert layer.running_mean is not None and layer.running_var is not None  # tracked
            mean = layer.running_mean.detach().double().numpy()
            inv = 1.0 / np.sqrt(layer.running_var.detach().double().numpy() + layer.eps)
            weights[-1] = weights[-1] * (g * inv)[:, None]
            biases[-1] = (biases[-1] - mean) * g * inv + beta
        elif isinstance(layer, (nn.ReLU, nn.Tanh)) and weights and acts[-1] == "none":
            acts[-1] = "relu" if isinstance(layer, nn.ReLU) else "tanh"
        else:
            raise UserInputError(f"agent actor has an unsupported layer {layer!r}")
    if hasattr(actor.mu, "inner"):
        # tanh(D(h(x) - h(0)) + offset): h(0) is a constant of the last bias
        zero = np.zeros((1, weights[0].shape[1]))
        h0 = NumpyActor(tuple(weights), tuple(biases), tuple(acts))(zero)[0]
        biases[-1] = biases[-1] - h0
        mu = actor.mu
        output = (float(mu.dead_zone), float(mu.leak), float(mu.offset))
        return NumpyActor(tuple(weights), tuple(biases), tuple(acts), output)
    return NumpyActor(tuple(weights), tuple(biases), tuple(acts))


def load_policy(path: Path) -> Any:
    """Rebuild the SB3 policy saved in an agent zip (CPU), or raise a one-line error."""
    from stable_baselines3.common.save_util import load_from_zip_file

    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"agent file {path} not found")
    try:
        data, params, _ = load_from_zip_file(path, device="cpu", print_system_info=False)
    except (zipfile.BadZipFile, ValueError, KeyError, RuntimeError, EOFError, OSError) as exc:
        raise UserInputError(
            f"agent file {path} is not a readable stable-baselines3 agent ({exc})"
        ) from None
    if not data or "policy_class" not in data or not params or "policy" not in params:
        raise UserInputError(
            f"agent file {path} is not a stable-baselines3 agent (no policy inside)"
        )
    obs_space, act_space = data.get("observation_space"), data.get("action_space")
    shape = getattr(obs_space, "shape", None)
    if not (shape and len(shape) == 1 and OBS_DIM <= shape[0] <= OBS_DIM + MAX_OBS_COMMANDS):
        raise UserInputError(
            f"agent {path} was trained for observations of shape {shape}; the ACC state needs"
            f" ({OBS_DIM} + K,) = [e, e_v, a, K commands] with 0 <= K <= {MAX_OBS_COMMANDS}"
        )
    if (
        act_space is None
        or getattr(act_space, "shape", None) != (1,)
        or not (np.allclose(act_space.low, -1.0) and np.allclose(act_space.high, 1.0))
    ):
        raise UserInputError(f"agent {path} has action space {act_space}; need Box(-1, 1, (1,))")
    try:
        policy = data["policy_class"](
            obs_space, act_space, lambda _: 0.0, **(data.get("policy_kwargs") or {})
        )
        policy.load_state_dict(params["policy"])
    except (TypeError, RuntimeError, KeyError) as exc:
        raise UserInputError(f"agent file {path} does not match its policy class ({exc})") from None
    policy.set_training_mode(False)
    return policy


@dataclass(frozen=True)
class DRLConfig:
    """The DRL controller's setting: which trained agent acts (docs/rl.md)."""

    agent: Path | None = field(
        default=None, metadata={"help": "trained agent (zip); none = the shipped one"}
    )

    def check(self, params: ACCParams) -> None:
        """The agent file exists (it is read only when the controller is built)."""
        if self.agent is not None and not Path(self.agent).is_file():
            raise UserInputError(f"agent file {self.agent} not found")


def build(params: ACCParams, config: DRLConfig) -> DRLController:
    """The DRL controller of ``config`` (loads the agent)."""
    return DRLController(config.agent, params)


class DRLController:
    """Deterministic actor of a trained agent; ``act`` returns u [m/s^2].

    An agent trained with the commands in its observation (``obs_commands`` K, declared by its
    input width and its metadata; docs/rl.md, "The robust agent") sees [e, e_v, a] and the last
    K commands sent, oldest first: the Observation's ``commands`` (the controller asks the loop
    for them through ``observation_commands``), else the commands it issued itself (the
    initial acceleration before the first).
    """

    name = "drl"

    def __init__(self, agent: Path | None = None, params: ACCParams | None = None) -> None:
        self.params = params or ACCParams()
        self.agent = Path(agent) if agent is not None else default_agent_path()
        self.actor = load_actor(self.agent)
        meta = metadata_path(self.agent)
        self.metadata: dict[str, Any] = json.loads(meta.read_text()) if meta.is_file() else {}
        self.observation_commands = _commands_of(self.actor, self.metadata, self.agent)
        self._sent: np.ndarray | None = None  # commands issued, oldest first, (N, K)
        self._nonfinite = 0
        self.modes = ModeSwitch(self.params)

    def reset(self) -> None:
        """Counters and the commands issued are reset (the policy itself is stateless)."""
        self._nonfinite = 0
        self._sent = None
        self.modes.reset()

    @property
    def acc_mode(self) -> float:
        """The law applied at the last step (docs/observation.md section 4; NaN: none yet)."""
        return self.modes.mode

    def act(self, obs: Observation) -> float:
        """Return u = u_min + (a + 1) (u_max - u_min) / 2 for the actor's a in [-1, 1].

        With a set speed (the ACC modes, docs/observation.md section 4) the agent is the follow
        law only: it was trained behind a leader, so without one the cruise law of
        :class:`~sumo_acc.controllers.modes.CruiseLaw` drives, and with one the lower command.
        """
        if modes_on(obs):
            u_follow = self._agent(obs) if obs.leader else None
            if u_follow is not None and not math.isfinite(u_follow):
                return u_follow
            u = self.modes.select(obs, u_follow, self.modes.cruise(obs))
        else:
            u = self._agent(obs)
        if self.observation_commands:
            self._issued(np.array([u]), obs.state[None, 2])
        return u

    def _agent(self, obs: Observation) -> float:
        state = obs.state
        if self.observation_commands:
            commands = self._commands(obs.commands[None], obs.state[None, 2])[0]
            state = np.concatenate([state, commands])
        a = self.actor.single(state)
        if not np.isfinite(a):
            self._nonfinite += 1
            return a
        return self.params.action_to_u(min(1.0, max(-1.0, a)))

    def _commands(self, observed: np.ndarray, a0: np.ndarray) -> np.ndarray:
        """The last K commands (N, K), oldest first: observed ones if there are K, else issued."""
        k = self.observation_commands
        if observed.shape[-1] >= k:
            return observed[:, observed.shape[-1] - k :]
        if self._sent is None or self._sent.shape[0] != a0.shape[0]:
            self._sent = np.repeat(np.asarray(a0, dtype=float)[:, None], k, axis=1)
        return self._sent

    def _issued(self, u: np.ndarray, a0: np.ndarray) -> None:
        """Remember the commands just issued (N,) [m/s^2]."""
        sent = self._commands(np.zeros((a0.shape[0], 0)), a0)
        sent[:, :-1] = sent[:, 1:]
        sent[:, -1] = u

    def act_batch(self, batch: ObservationBatch) -> np.ndarray:
        """The commands u [m/s^2] of N vehicles in one actor call, shape (N,).

        Equal to :meth:`act` row by row to rounding (a matrix product instead of N
        matrix-vector products); non-finite actions pass through unchanged and are counted.
        """
        state = batch.state
        if self.observation_commands:
            state = np.hstack([state, self._commands(batch.commands, batch.state[:, 2])])
        a = self.actor(state)[:, 0]
        finite = np.isfinite(a)
        self._nonfinite += int(a.size - np.count_nonzero(finite))
        to_u = self.params.action_to_u
        u = np.array([to_u(x) for x in np.clip(a, -1.0, 1.0).tolist()])
        u = np.where(finite, u, a)
        if self.observation_commands:
            self._issued(u, batch.state[:, 2])
        return u

    def diagnostics(self) -> dict[str, Any]:
        """The agent used and how many non-finite actions were produced."""
        return {
            "agent": str(self.agent),
            "nonfinite_actions": self._nonfinite,
            "solver_failures": 0,
        }


def _commands_of(actor: NumpyActor, metadata: dict[str, Any], agent: Path) -> int:
    """The commands K in the agent's observation: its input width past [e, e_v, a].

    Metadata that declares another K (``hyper_parameters.obs_commands``) is an error.
    """
    k = int(actor.weights[0].shape[1]) - OBS_DIM
    declared = metadata.get("hyper_parameters", {}).get("obs_commands", k)
    if declared != k:
        raise UserInputError(
            f"agent {agent}: its metadata declares obs_commands {declared!r} but the actor "
            f"reads {k} commands"
        )
    return k
