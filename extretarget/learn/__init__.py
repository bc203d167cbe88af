"""Training the learned push (issue 6): a goal-conditioned PPO policy trained on a floating
effector (or the simulated Panda) in the sim backend's world, exported as numpy weights. Training
only: the policy's inference (`primitives/push_policy.py`), its observation
(`primitives/push_observation.py`) and the controller that runs it on the arm
(`primitives/push_learned.py`) live with the push primitive; its evaluation in
`extretarget.evaluate.learned_push`.

    env.py        training env (tasks, domain randomisation, reward) on a floating effector
    panda_env.py  the simulated Panda: the gymnasium env `envs.push` behind the trainer's reset(task) / step
    rollout.py    the env of an effector, episodes, held-out success (the training loop's validation)
    ppo.py        compact PPO in torch (training only)
    train.py      vector envs across processes, the training loop, checkpoints, export
    cli.py        `extretarget learn-push`
"""
