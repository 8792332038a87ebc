import torch as th

# Two cores; the tests' networks are tiny: one thread is faster and keeps runs reproducible.
th.set_num_threads(1)
