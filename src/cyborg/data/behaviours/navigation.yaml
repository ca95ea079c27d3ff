# Navigation: plan where to go, move there (or wander),
# then talk about the place. Included by default.yaml.
#
# The three states sit in the compound state `navigation`, whose
# `aborted: idle` applies to all of them unless a child says otherwise
# (navigation_moving talks about being stuck instead).
version: 1

x-always: &always {stop: conversation}   # as in default.yaml: valid in every state

# How navigation plugs into the rest of the behaviour: transitions added to
# states defined in default.yaml.
extend:
  idle:
    transitions:
      navigation_emotional: navigation_planning
      navigation_scheduler: navigation_planning
      navigation_command: navigation_planning
  music:
    transitions:
      navigation_command: navigation_planning   # "go to the cafeteria" during music
  conversation:
    # Navigation answers place questions ("where is ...?") inside a conversation.
    resources: {speaker: cyborg_navigation}
    transitions:
      navigation_information: navigation_talking
      navigation_feedback: navigation_talking
      navigation_command: navigation_talking   # talking confirms ("At once.") or refuses

# Wandering is passing time: the robot is free to talk there. navigation_moving is
# also the state of a trip, which the statechart cannot tell apart from wandering: a
# module that must not interrupt a trip sends its event only while the parameter
# /cyborg_navigation/wandering is true (as the conversation module does).
groups:
  free_to_talk: [navigation_moving]

states:
  navigation:
    description: Going somewhere and talking about places.
    initial: navigation_planning
    transitions: {<<: *always, aborted: idle}   # a stop: the base stops, the robot listens
    states:
      navigation_planning:
        description: Chooses a destination (or wandering) from the event and the mood.
        action: cyborg_navigation/planning
        resources: {base: cyborg_navigation, speaker: cyborg_navigation}
        limits: {max_duration: 30}
        transitions:
          navigation_start_moving: navigation_moving
          navigation_start_wandering: navigation_moving

      navigation_moving:
        description: Drives to the destination, or wanders while bored or curious.
        action: cyborg_navigation/moving
        resources: {base: cyborg_navigation, speaker: cyborg_navigation}
        limits: {max_duration: 900, preempt_timeout: 3.0}   # stopping the base takes a moment
        transitions:
          succeeded: navigation_talking       # arrived
          aborted: navigation_talking         # stuck: says so
          navigation_wandering_completed: idle
          # a user may interrupt wandering (the robot is only passing time): the
          # conversation module sends this only while wandering, never on the way
          conversation_detected: conversation
          # listening on the way (a trip or wandering): a new destination re-plans
          # (the base keeps moving until the new goal replaces the old one); "never
          # mind" stops the base and waits for the visitor in the conversation.
          # Questions on the way ("how long?") are answered in this state: the
          # speaker is navigation's here, so no transition is needed.
          navigation_command: navigation_planning
          navigation_cancel: conversation

      navigation_talking:
        description: Names the place, gives an opinion or offers to show the way.
        action: cyborg_navigation/talking
        resources: {base: cyborg_navigation, speaker: cyborg_navigation}
        limits: {max_duration: 120}
        transitions:
          navigation_command: navigation_planning
          navigation_feedback_completed: conversation
          succeeded: idle
