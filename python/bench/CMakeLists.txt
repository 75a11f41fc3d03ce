# (bench: to do)
