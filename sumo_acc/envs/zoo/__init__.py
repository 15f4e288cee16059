"""rl_zoo3 hyperparameters for both environments: ``--conf-file sumo_acc.envs.zoo.<algo>``.

rl_zoo3 imports the module named by ``--conf-file`` and reads its ``hyperparams`` (one entry per
environment id). SB3's defaults otherwise; the SUMO environment has ``n_envs`` 1 (use
``--vec-env subproc`` for more, libsumo in every worker); rl_zoo3's in-process evaluation
environment runs on the traci backend (``docs/traffic.md``, "Backends"). See README "Train your
own agent".
"""
