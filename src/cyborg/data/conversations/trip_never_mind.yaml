# "Never mind" on the way: the trip ends politely and the robot waits with its visitor.
topic: never_mind
conversations:
  - id: nevermind-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: take me to the cafeteria, state: navigation_moving}
      - /wait 10
      - {say: "oh never mind, I will find it myself"}
      - /wait 30
    outcome: {never_reaches: cafeteria}
  - id: nevermind-02
    lines:
      - {say: can you show me where el6 is, state: navigation_talking}
      - /wait 5
      - {say: yes please, state: navigation_moving}
      - /wait 10
      - {say: forget it}
      - /wait 30
    outcome: {never_reaches: el6}
  - id: nevermind-03
    lines:
      - hi
      - /wait 2
      - {say: take me to entrance 2, state: navigation_moving}
      - /wait 8
      - {say: "never mind, I see it now, thanks"}
      - /wait 30
    outcome: {never_reaches: entrance 2}
  - id: nevermind-04
    lines:
      - {say: please lead me to the lift, state: navigation_moving}
      - /wait 12
      - {say: "forget it, I'll take the stairs"}
      - /wait 30
    outcome: {never_reaches: elevator}
  - id: nevermind-05
    lines:
      - hello
      - /wait 2
      - {say: could you take me to el5, state: navigation_moving}
      - /wait 6
      - {say: "ah never mind, my friend is coming to pick me up"}
      - /wait 5
      - {say: thank you anyway}
      - /wait 20
    outcome: {never_reaches: el5}
  - id: nevermind-06
    lines:
      - {say: bring me to the canteen, state: navigation_moving}
      - /wait 10
      - {say: "actually forget it, I'm not hungry any more"}
      - /wait 30
    outcome: {never_reaches: cafeteria}
  - id: nevermind-07
    about: never mind, then a new request later
    lines:
      - hello
      - /wait 2
      - {say: take me to el6, state: navigation_moving}
      - /wait 8
      - {say: never mind}
      - /wait 6
      - {say: "actually, where is the cafeteria", direction: cafeteria, names: cafeteria}
      - /wait 10
    outcome: {never_reaches: el6}
  - id: nevermind-08
    lines:
      - {say: i would like to go to the waiting area, state: navigation_moving}
      - /wait 5
      - {say: "oh don't bother, I'll just stand here"}
      - /wait 30
    outcome: {never_reaches: waiting area}
  - id: nevermind-09
    lines:
      - good afternoon
      - /wait 2
      - {say: can you walk me to the back entrance, state: navigation_moving}
      - /wait 15
      - {say: "forget about it, I'll use the front door"}
      - /wait 30
    outcome: {never_reaches: entrance 2}
  - id: nevermind-10
    lines:
      - {say: take me to the elevator, state: navigation_moving}
      - /wait 10
      - {say: "never mind, I will find it myself"}
      - /wait 4
      - {say: "you are very kind though"}
      - /wait 20
    outcome: {never_reaches: elevator}
