"""Training data from one demo: trials of a suite cell recorded as a LeRobot v3.0 dataset
(`generate`), replayed open loop (`replay`); see generate.py and lerobot.py. Needs the dataset
extra (pyarrow, av), imported where used."""
