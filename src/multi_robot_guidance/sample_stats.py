"""Sample statistics shared by the agreement checks and the study analysis."""
import math


def mean_se(values):
    """(mean, standard error of the mean) of a sample; the standard error is NaN below two
    values (no spread to estimate)."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan")
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return mean, sd / math.sqrt(n)
