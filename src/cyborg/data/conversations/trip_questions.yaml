# Questions on the way ("how long", "where are we going", "how far is it"), answered
# from the planner's remaining route without stopping.
topic: questions_on_the_way
conversations:
  - id: onway-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: take me to the cafeteria, state: navigation_moving}
      - /wait 10
      - {say: "excuse me, how long will it take", keeps_moving: true, mentions: [second, seconds, minute, minutes]}
      - /wait 60
    outcome: {reaches: cafeteria}
  - id: onway-02
    lines:
      - {say: can you take me to el6, state: navigation_moving}
      - /wait 8
      - {say: where are we going, names: el6, keeps_moving: true}
      - /wait 70
    outcome: {reaches: el6}
  - id: onway-03
    lines:
      - hi
      - /wait 2
      - {say: bring me to entrance 2 please, state: navigation_moving}
      - /wait 10
      - {say: how far is it, keeps_moving: true, mentions: [m, metres, meters]}
      - /wait 60
    outcome: {reaches: entrance 2}
  - id: onway-04
    lines:
      - {say: take me to the lift, state: navigation_moving}
      - /wait 6
      - {say: are we nearly there, keeps_moving: true}
      - /wait 60
    outcome: {reaches: elevator}
  - id: onway-05
    lines:
      - hello
      - /wait 2
      - {say: show me the way to el5, state: navigation_moving}
      - /wait 5
      - {say: how long until we get there, keeps_moving: true, mentions: [second, seconds, minute, minutes]}
      - /wait 5
      - {say: and how far is it still, keeps_moving: true, mentions: [m, metres, meters]}
      - /wait 60
    outcome: {reaches: el5}
  - id: onway-06
    lines:
      - {say: take me to the waiting area, state: navigation_moving}
      - /wait 4
      - {say: "sorry, where did you say we are going", names: waiting area, keeps_moving: true}
      - /wait 40
    outcome: {reaches: waiting area}
  - id: onway-07
    lines:
      - good morning
      - /wait 2
      - {say: i need the cafeteria, state: navigation_moving}
      - /wait 12
      - {say: is it much further, keeps_moving: true}
      - /wait 60
    outcome: {reaches: cafeteria}
  - id: onway-08
    lines:
      - {say: walk me to the main entrance please, state: navigation_moving}
      - /wait 4
      - {say: how many metres is it, keeps_moving: true, mentions: [m, metres, meters]}
      - /wait 40
    outcome: {reaches: entrance}
  - id: onway-09
    lines:
      - hello
      - /wait 2
      - {say: take me to el6, state: navigation_moving}
      - /wait 10
      - {say: what is el6 like, keeps_moving: true, names: el6}
      - /wait 70
    outcome: {reaches: el6}
  - id: onway-10
    lines:
      - {say: please guide me to the canteen, state: navigation_moving}
      - /wait 8
      - {say: "how long does it take to walk there", keeps_moving: true, mentions: [second, seconds, minute, minutes]}
      - /wait 8
      - {say: "great, thanks", keeps_moving: true}
      - /wait 60
    outcome: {reaches: cafeteria}
  - id: onway-11
    lines:
      - hey robot
      - /wait 2
      - {say: bring me to the elevator, state: navigation_moving}
      - /wait 10
      - {say: where are you taking me, names: elevator, keeps_moving: true}
      - /wait 60
    outcome: {reaches: elevator}
  - id: onway-12
    lines:
      - {say: take me to the back entrance, state: navigation_moving}
      - /wait 15
      - {say: how much longer, keeps_moving: true, mentions: [second, seconds, minute, minutes]}
      - /wait 60
    outcome: {reaches: entrance 2}
  - id: onway-13
    lines:
      - hi
      - /wait 2
      - {say: can you take me to el5, state: navigation_moving}
      - /wait 6
      - {say: what time is it by the way, keeps_moving: true, says_time: true}
      - /wait 60
    outcome: {reaches: el5}
  - id: onway-14
    lines:
      - {say: take me to the cafeteria, state: navigation_moving}
      - /wait 10
      - {say: how far away is the cafeteria from here, keeps_moving: true, mentions: [m, metres, meters]}
      - /wait 60
    outcome: {reaches: cafeteria}
