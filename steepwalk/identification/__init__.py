"""Model identification: CoM from static poses, friction estimation."""
