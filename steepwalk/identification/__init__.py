"""Model identification, the fits only (no simulator): CoM least squares and RLS, friction, feet.

The closed-loop procedures that drive the robot to collect the data (``identify-com``,
``estimate-friction``, ``identify-foot``) are in :mod:`steepwalk.experiments`.
"""
