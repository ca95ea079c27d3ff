initial: idle
states:
  idle:
    transitions: {go: navigation}
  navigation:
    initial: navigation_planing
    transitions: {aborted: idle}
    states:
      navigation_planning: {transitions: {done: navigation_moving}}
      navigation_moving: {transitions: {done: idle}}
