# A change of mind said on the way: the new destination replaces the old one; the robot
# says so and re-plans without stopping, and never goes on to the first place.
topic: change_of_mind
conversations:
  - id: mind-01
    about: the issue's own example, 10 s into a trip to the cafeteria
    lines:
      - hello
      - /wait 2
      - {say: can you take me to the cafeteria please, state: navigation_moving}
      - /wait 10
      - {say: "no wait, I want to go to el6 instead", names: el6, keeps_moving: true}
      - /wait 90
    outcome: {reaches: el6, never_reaches: cafeteria}
  - id: mind-02
    lines:
      - {say: take me to the cafeteria, state: navigation_moving}
      - /wait 8
      - {say: "actually, could we go to the waiting area", names: waiting area, keeps_moving: true}
      - /wait 60
    outcome: {reaches: waiting area, never_reaches: cafeteria}
  - id: mind-03
    lines:
      - good morning
      - /wait 2
      - {say: show me the way to entrance 2, state: navigation_moving}
      - /wait 6
      - {say: "sorry, I changed my mind, the main entrance please", names: entrance, keeps_moving: true}
      - /wait 60
    outcome: {reaches: entrance, never_reaches: entrance 2}
  - id: mind-04
    lines:
      - hi there
      - /wait 2
      - {say: i need to get to el5, state: navigation_moving}
      - /wait 8
      - {say: "oh wait, my lecture is in el6 not el5", names: el6, keeps_moving: true}
      - /wait 70
    outcome: {reaches: el6}
  - id: mind-05
    lines:
      - {say: could you bring me to the lift, state: navigation_moving}
      - /wait 10
      - {say: "hmm, let's go to the cafeteria first instead", names: cafeteria, keeps_moving: true}
      - /wait 90
    outcome: {reaches: cafeteria, never_reaches: elevator}
  - id: mind-06
    lines:
      - hello robot
      - /wait 2
      - {say: please take me to the back entrance, state: navigation_moving}
      - /wait 12
      - {say: "no no, I meant the front door", names: entrance, keeps_moving: true}
      - /wait 70
    outcome: {reaches: entrance, never_reaches: entrance 2}
  - id: mind-07
    lines:
      - {say: go to the waiting area, state: navigation_moving}
      - /wait 4
      - {say: "wait, take me to el5 instead", names: el5, keeps_moving: true}
      - /wait 60
    outcome: {reaches: el5}
  - id: mind-08
    about: two changes of mind on one trip
    lines:
      - hello
      - /wait 2
      - {say: take me to the canteen, state: navigation_moving}
      - /wait 8
      - {say: "actually I'd rather go to the lift", names: elevator, keeps_moving: true}
      - /wait 8
      - {say: "no sorry, el6 after all", names: el6, keeps_moving: true}
      - /wait 80
    outcome: {reaches: el6, never_reaches: cafeteria}
  - id: mind-09
    lines:
      - {say: can you walk me to el6, state: navigation_moving}
      - /wait 10
      - {say: "change of plan, I need the information desk", names: information desk, keeps_moving: true}
      - /wait 60
    outcome: {never_reaches: el6}
  - id: mind-10
    lines:
      - hey
      - /wait 2
      - {say: lead me to the elevator please, state: navigation_moving}
      - /wait 15
      - {say: "forget the lift, I will take the stairs, can we go to the waiting room", names: waiting area}
      - /wait 60
    outcome: {reaches: waiting area, never_reaches: elevator}
  - id: mind-11
    lines:
      - {say: bring me to the cafe, state: navigation_moving}
      - /wait 6
      - {say: "I want to go to entrance 2 instead", names: entrance 2, keeps_moving: true}
      - /wait 70
    outcome: {reaches: entrance 2}
  - id: mind-12
    lines:
      - hello there
      - /wait 2
      - {say: "i'm looking for el5, can you take me", state: navigation_moving}
      - /wait 10
      - {say: "oh sorry, my friend says it's in el6, can we go there instead", names: el6, keeps_moving: true}
      - /wait 70
    outcome: {reaches: el6}
