"""`cyborg replay LOG.jsonl`: the dashboard over a recorded run, with a time slider."""
