"""The motivator: chooses activities by reward when no module wants control, and explains why."""
