"""dmgait: finger-gaiting tasks for the DeepMind Control Suite.

Five fingers, fifteen joints, an object held by the fingertips only and turned
about an axis of the hand. Load a task with `dmgait.suite.load("hand", name)`.
"""
