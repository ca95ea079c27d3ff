# The default behaviour of the cyborg: the state graph of the thesis, with the
# navigation states in their own file. That file plugs
# itself in: its `extend:` adds the transitions from idle and conversation into
# navigation, so removing the include removes navigation cleanly.
#
# Format reference: docs/behaviour-files.md. Check it with `cyborg check`,
# draw it with `cyborg graph -o behaviour.svg`.
#
# One deliberate deviation from the thesis: the five question states (joke,
# weather, selfie, simon_says, follower) end `succeeded -> conversation`, not
# `-> idle`, so that the motivator can keep a conversation going with one
# question after another (scenario D). The conversation itself ends
# `succeeded -> idle` once the user has been silent for a while.
#
# `stop` ("stop", "wait", "be quiet", or the stop command of the console and the
# dashboard) is valid in every state: the robot stops what it does and waits
# for the user in the conversation. Each state merges `*always`; a fragment
# that adds a state should merge its own copy (see navigation.yaml).
version: 1
initial: idle
include: [navigation.yaml]

x-always: &always {stop: conversation}
# What a user may ask for by name ("tell me a joke", "let's play Simon says"): the
# conversation module sends these events in every state; these states take them.
x-requests: &requests
  joke_tell: joke
  weather_tell: weather
  selfie_take: selfie
  simon_says_play: simon_says
  follower_follow: follower

# Where a module's event may take the robot, for a fragment's `extend:` (it names the
# group instead of each state). navigation.yaml adds its own states to them.
groups:
  # The robot is free to talk: nothing it does here is lost by a new topic. A module
  # that starts a talk of its own (a greeter) extends this group, not idle alone: in
  # the running system the robot is seldom idle for long (a greeting starts a
  # conversation, the motivator keeps it busy).
  free_to_talk: [idle, music, conversation]
  # Everywhere but navigation (a trip, wandering, or talking about a place): for an
  # event that may interrupt a question but must never stop the base.
  not_navigating: [idle, music, conversation, joke, weather, selfie, simon_says, follower]

defaults:
  server_timeout: 5.0     # the thesis waited 5 s for an action server
  preempt_timeout: 2.0    # a module gets 2 s to confirm a cancel

states:
  idle:
    description: Nothing to do; the robot slowly gets bored (its mood sinks).
    action: cyborg_idle/idle
    transitions:
      <<: [*always, *requests]
      music_play: music
      conversation_detected: conversation
      conversation_interest: conversation
      aborted: idle

  music:
    description: Plays some music, then succeeds; a user who talks interrupts it.
    action: cyborg_music/music
    resources: {speaker: cyborg_music}
    limits: {max_duration: 300}
    transitions:
      <<: [*always, *requests]
      conversation_detected: conversation
      conversation_interest: conversation
      succeeded: idle
      aborted: idle

  conversation:
    description: Talks with a user; succeeds after a silence.
    action: cyborg_conversation/conversation
    resources: {speaker: cyborg_conversation}
    limits: {max_duration: 600}
    transitions:
      <<: [*always, *requests]   # a stop in the conversation: it says so, listens again
      music_play: music
      succeeded: idle
      aborted: idle

  # The question states: each asks its question, acts on a yes, and succeeds;
  # the conversation goes on (see the deviation above).
  joke:
    description: Asks "Would you like to hear a joke?" and acts on a yes (at once when asked for).
    action: cyborg_joke/joke
    resources: {speaker: cyborg_joke}
    limits: {max_duration: 60}
    transitions: {<<: *always, succeeded: conversation, aborted: idle}

  weather:
    description: Asks "Shall I tell you what I think of the weather?" and acts on a yes (at once when asked for).
    action: cyborg_weather/weather
    resources: {speaker: cyborg_weather}
    limits: {max_duration: 60}
    transitions: {<<: *always, succeeded: conversation, aborted: idle}

  selfie:
    description: Asks "Do you want to take a selfie with me?" and acts on a yes (at once when asked for).
    action: cyborg_selfie/selfie
    resources: {speaker: cyborg_selfie}
    limits: {max_duration: 60}
    transitions: {<<: *always, succeeded: conversation, aborted: idle}

  simon_says:
    description: Asks "Do you want to play Simon says?" and acts on a yes (at once when asked for).
    action: cyborg_simon_says/simon_says
    resources: {speaker: cyborg_simon_says}
    limits: {max_duration: 60}
    transitions: {<<: *always, succeeded: conversation, aborted: idle}

  follower:
    description: Asks "Shall I follow you?" and acts on a yes (at once when asked for).
    action: cyborg_follower/follower
    resources: {speaker: cyborg_follower}
    limits: {max_duration: 60}
    transitions: {<<: *always, succeeded: conversation, aborted: idle}
