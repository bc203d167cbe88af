"""The learned push (issue 6): a goal-conditioned PPO policy trained on a floating fingertip in the
sim backend's world, shipped as numpy weights, run on the Panda through Cartesian control.

    env.py      training env (tasks, domain randomisation, observation shared with the Panda)
    ppo.py      compact PPO in torch (training only)
    policy.py   numpy MLP inference of a shipped policy (no torch)
    train.py    vector envs across processes, the training loop, checkpoints, export
    evaluate.py held-out success on the fingertip and on the simulated Panda
    push_controller.py  the policy behind the push primitive's interface
"""
