"""`steepwalk feasibility`: --theta, --region-step and --set are checked by name."""


def test_theta_must_be_angles(cli_error):
    """--theta that is not a list of angles in [0, 89] deg names the flag."""
    assert "--theta" in cli_error(["feasibility", "groove60", "--theta", "50,abc"])
    assert "--theta 95.0" in cli_error(["feasibility", "groove60", "--theta", "95"])


def test_region_step_and_set_are_checked(cli_error):
    """--region-step outside (0, 0.2] m and a bad --set key are refused before anything runs."""
    assert "--region-step" in cli_error(["feasibility", "groove60", "--region-step", "0"])
    assert "gait.posture" in cli_error(["feasibility", "groove60", "--set", "gait.posture=x"])
