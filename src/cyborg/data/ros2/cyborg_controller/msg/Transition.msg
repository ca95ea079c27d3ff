# The project's addition (not on the robot): every transition with its reason and timings.
# from_states/to_states: the active leaf states before and after; sender: the node that
# sent the event; durations in seconds on the controller's clock.
string event
string sender
string[] from_states
string[] to_states
float64 stamp
float64 queued_for
float64 preempt_duration
string note
