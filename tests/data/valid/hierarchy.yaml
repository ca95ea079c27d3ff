# compound, parallel and inherited transitions, with an include
version: 1
initial: idle
include: [hierarchy_fragment.yaml]
defaults: {server_timeout: 3.0, preempt_timeout: 1.5}
states:
  idle:
    action: /cyborg_idle/idle
    transitions: {go: navigation, party: both, aborted: idle}
  navigation:
    initial: navigation_planning
    transitions: {aborted: idle, stop: idle}
    limits: {max_duration: 100}
    states:
      navigation_planning:
        action: cyborg_navigation/planning
        resources: {base: /cyborg_navigation}
        transitions: {navigation_start_moving: navigation_moving}
      navigation_moving:
        action: cyborg_navigation/moving
        resources: {base: [cyborg_navigation, rosarnl_node]}
        limits: {max_duration: null, preempt_timeout: 4}
        transitions: {succeeded: idle, aborted: navigation_planning}
