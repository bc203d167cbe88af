"""`python -m extretarget`: the command line (as the `extretarget` script)."""

from .cli import main

main()
