# Corrections inside a sentence ("X no wait Y", "not X, Y"): the last intended place.
topic: corrections
conversations:
  - id: correct-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: go to the cafeteria no wait the lift, names: elevator, state: navigation_moving}
      - /wait 60
    outcome: {reaches: elevator, never_reaches: cafeteria}
  - id: correct-02
    lines:
      - {say: "take me to el5, sorry, I mean el6", names: el6, state: navigation_moving}
      - /wait 60
      - {say: "thanks a lot"}
      - /wait 4
    outcome: {reaches: el6}
  - id: correct-03
    lines:
      - hi
      - /wait 2
      - {say: "not the cafeteria, the waiting area please", names: waiting area, state: navigation_moving}
      - /wait 40
    outcome: {reaches: waiting area, never_reaches: cafeteria}
  - id: correct-04
    lines:
      - {say: "where is entrance 2, no, I mean the main entrance", names: entrance, direction: entrance}
      - /wait 10
      - {say: thanks}
      - /wait 4
  - id: correct-05
    lines:
      - good morning
      - /wait 2
      - {say: "bring me to the lift, or rather the cafeteria", names: cafeteria, state: navigation_moving}
      - /wait 60
    outcome: {reaches: cafeteria, never_reaches: elevator}
  - id: correct-06
    lines:
      - {say: "can you show me el6 oh wait el5", names: el5}
      - /wait 10
      - {say: yes please, state: navigation_moving}
      - /wait 50
    outcome: {reaches: el5}
  - id: correct-07
    lines:
      - hello
      - /wait 2
      - {say: "take me to the front door, no sorry, the back entrance", names: entrance 2, state: navigation_moving}
      - /wait 70
    outcome: {reaches: entrance 2}
  - id: correct-08
    lines:
      - {say: "I want to go to the canteen, actually no, the waiting room", names: waiting area, state: navigation_moving}
      - /wait 40
      - {say: "perfect, thank you"}
      - /wait 4
    outcome: {reaches: waiting area, never_reaches: cafeteria}
  - id: correct-09
    lines:
      - hey
      - /wait 2
      - {say: "where is el5 I mean el6", names: el6, direction: el6}
      - /wait 10
      - {say: "ok thanks"}
      - /wait 4
  - id: correct-10
    lines:
      - {say: "take me to the elevator, not the cafeteria", names: elevator, state: navigation_moving}
      - /wait 60
      - {say: "thanks"}
      - /wait 4
    outcome: {reaches: elevator, never_reaches: cafeteria}
