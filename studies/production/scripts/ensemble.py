"""Seeds combined: the one place where the runs of one state point (phi, T) that differ only by
run.seed become one number with an error.

combine(values, errors) -> (mean, error from the spread, error from the runs' own errors): the
mean over the seeds; sd / sqrt(n) (sd with n - 1, NaN for one seed), the standard error of the
mean from the spread between independent runs (own packing and kicks per seed); and
sqrt(sum e_i^2) / n, what the runs' block errors alone would give (a check on them: the two
agree within the scatter of a spread of n values when the block errors are honest).
"""
import math


def combine(values, errors):
    n = len(values)
    mean = sum(values) / n
    spread = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1) / n) if n > 1 else math.nan
    own = math.sqrt(sum(e * e for e in errors)) / n
    return mean, spread, own
