"""extretarget: one-shot transfer of long-horizon extrinsic manipulation through contact retargeting."""

__version__ = "0.1.0"
