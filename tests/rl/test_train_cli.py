import json

import pytest

from sumo_acc.cli import main


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--algo", "sac", "--batch-norm"], "batch norm"),
        (["--steps", "0"], "total_steps"),
        (["--n-envs", "0"], "n_envs"),
        (["--resume"], "cannot resume"),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, extra, message):
    assert main(["train", "--out", str(tmp_path / "run"), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err


def test_cli_trains_and_episode_accepts_drl(tmp_path, capsys):
    out = tmp_path / "run"
    args = [
        "train",
        "--out",
        str(out),
        "--steps",
        "400",
        "--learning-starts",
        "200",
        "--eval-every",
        "400",
        "--n-val",
        "1",
        "--buffer-size",
        "2000",
        "--no-progress",
        "--no-tensorboard",
        "--seed",
        "3",
        "--algo",
        "td3",
    ]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["steps"] == 400 and not report["interrupted"]
    assert main(["episode", "--controller", "drl", "--agent", report["best_model"], "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "ok" and summary["steps"] == 200
    assert summary["config"]["controller"] == "drl" and summary["diagnostics"]["agent"].endswith(
        ".zip"
    )


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--batch-norm", "--n-envs", "2"], "one env"),  # batch norm itself is accepted
        (["--no-batch-norm", "--algo", "td3"], "algo ddpg only"),
        (["--no-batch-norm", "--n-step", "3"], "1-step returns"),
        (["--no-batch-norm", "--train-freq", "3", "--eval-every", "1000"], "multiple of"),
    ],
)
def test_jax_backend_bad_input_exits_2_before_importing_jax(tmp_path, capsys, extra, message):
    import sys

    jax_loaded = "jax" in sys.modules
    out = tmp_path / "run"
    assert main(["train", "--backend", "jax", "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err
    assert not out.exists()
    assert ("jax" in sys.modules) == jax_loaded


def test_config_file_with_flags_on_top(tmp_path):
    from sumo_acc.cli import build_parser
    from sumo_acc.commands.train import config_from_args
    from sumo_acc.rl.config import TrainConfig

    path = tmp_path / "train.toml"
    path.write_text('algo = "td3"\ntotal_steps = 500\nhidden = [16, 16]\nseed = 1\n')
    parser = build_parser("train")
    args = parser.parse_args(["train", "--out", str(tmp_path / "o"), "--config", str(path)])
    assert config_from_args(args) == TrainConfig(
        algo="td3", total_steps=500, hidden=(16, 16), seed=1
    )
    args = parser.parse_args(
        [
            "train",
            "--out",
            str(tmp_path / "o"),
            "--config",
            str(path),
            "--seed",
            "7",
            "--steps",
            "9",
        ]
    )
    assert config_from_args(args) == TrainConfig(algo="td3", total_steps=9, hidden=(16, 16), seed=7)


@pytest.mark.parametrize(
    "text, message",
    [
        ("algoo = 'td3'\n", "unknown key(s) algoo; allowed: actor_lr, algo"),
        ("hidden = 'wide'\n", "hidden must be a list (an integer each), got 'wide'"),
        ("algo = 'td4'\n", "algo must be one of 'ddpg', 'td3', 'sac', got 'td4'"),
        ("algo = \n", "not valid TOML"),
    ],
)
def test_bad_config_files_exit_2_naming_the_file(tmp_path, capsys, text, message):
    path = tmp_path / "train.toml"
    path.write_text(text)
    assert main(["train", "--out", str(tmp_path / "run"), "--config", str(path), "--check"]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and str(path) in err and "\n" not in err, err
