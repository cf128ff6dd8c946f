"""walkfit: fit a procedural walk to motion capture by hill climbing and simulated annealing.

A teaching and exploration reproduction of Liang & Li, "Enhancing Procedural Animation with
Motion Capture Data". See the README and ``docs/ARCHITECTURE.md``.
"""
__version__ = "0.1.0"
