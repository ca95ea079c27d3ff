"""The thesis's observed scenarios A-D (digest section 9) as scripts on simulated time."""
