"""Motion control: PD laws, the GRF QP, regularisers, torque map, baselines.

The controllers' settings (``control.config``) live here too.
"""
