"""Motion control: centroidal PD laws, the GRF QP, regularisers, torque mapping, baselines."""
