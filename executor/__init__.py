"""Execute FOON task trees in a headless MuJoCo scene and record every step."""
