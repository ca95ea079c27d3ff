# The robot's original behaviour graph, as the thesis's controller built it
# (thomas1814/cyborg_controller, src/controller.py), for the thesis profile:
# `cyborg ros up --profile thesis`. Its names are the original's, misspellings
# included, so that modules written for the original robot plug in unchanged
# and the original controller can drive cyborg's modules:
#
# - action servers `cyborg_navigation/planing`, `cyborg_conversation/joke` (and
#   weather, selfie, simon_says, follower), which the profile makes cyborg's
#   modules serve;
# - the outcome spelled `succeded` (read as the outcome `succeeded`) and the
#   scheduler's event `navigation_schedualer`;
# - the speaker resource `trollface` (the speaker gatekeeper knows it);
# - speech starts a conversation with `conversation_interest` (the original's
#   idle and music have no `conversation_detected`).
#
# What differs from the original: cyborg bounds preemption (`preempt_timeout`,
# 2 s; the original waited without limit), and the navigation states are flat
# here as they were there. Format: docs/behaviour-files.md.
version: 1
initial: idle

defaults:
  server_timeout: 5.0     # the original waited 5 s for an action server
  preempt_timeout: 2.0    # the original waited without limit (see docs/ros.md)

states:
  idle:
    action: cyborg_idle/idle
    transitions:
      conversation_interest: conversation
      navigation_schedualer: navigation_planing
      navigation_emotional: navigation_planing
      navigation_command: navigation_planing
      music_play: music
      aborted: idle

  conversation:
    action: cyborg_conversation/conversation
    resources: {trollface: cyborg_conversation}
    transitions:
      navigation_feedback: navigation_talking
      navigation_command: navigation_talking
      navigation_information: navigation_talking
      simon_says_play: simon_says
      selfie_take: selfie
      follower_follow: follower
      weather_tell: weather
      joke_tell: joke
      succeded: idle
      aborted: idle

  navigation_planing:
    action: cyborg_navigation/planing
    resources: {base: cyborg_navigation}
    transitions:
      navigation_start_wandering: navigation_moving
      navigation_start_moving: navigation_moving
      succeded: navigation_talking
      aborted: navigation_talking

  navigation_moving:
    action: cyborg_navigation/moving
    resources: {base: cyborg_navigation}
    limits: {preempt_timeout: 3.0}   # stopping the base takes a moment
    transitions:
      navigation_wandering_completed: idle
      succeded: navigation_talking
      aborted: navigation_talking

  navigation_talking:
    action: cyborg_navigation/talking
    resources: {base: cyborg_navigation, trollface: cyborg_navigation}
    transitions:
      navigation_feedback_completed: conversation
      navigation_command: navigation_planing
      succeded: idle
      aborted: idle

  music:
    action: cyborg_music/music
    resources: {}
    transitions:
      conversation_interest: conversation
      succeded: idle
      aborted: idle

  simon_says:
    action: cyborg_conversation/simon_says
    resources: {trollface: cyborg_simon_says}
    transitions: {succeded: conversation, aborted: conversation}

  selfie:
    action: cyborg_conversation/selfie
    resources: {trollface: cyborg_selfie}
    transitions: {succeded: conversation, aborted: conversation}

  follower:
    action: cyborg_conversation/follower
    resources: {trollface: cyborg_follower}
    transitions: {succeded: conversation, aborted: conversation}

  weather:
    action: cyborg_conversation/weather
    resources: {trollface: cyborg_weather}
    transitions: {succeded: conversation, aborted: conversation}

  joke:
    action: cyborg_conversation/joke
    resources: {trollface: cyborg_joke}
    transitions: {succeded: conversation, aborted: conversation}
