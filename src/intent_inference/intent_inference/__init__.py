"""Recursive Bayesian operator-intent filter over known goals."""
