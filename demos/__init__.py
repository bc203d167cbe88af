# Marks this folder as the package extretarget.examples_data.demos (setup.py maps it there) so
# the built-in files ship in the wheel; `extretarget examples DIR` copies the folder without it.
