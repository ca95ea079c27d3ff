# Arrival: "this is the cafeteria", then the robot stays with its visitor (about 20 s)
# for thanks, a next request or a question, before it wanders or leaves on its own.
topic: arrival
conversations:
  - id: arrive-01
    about: the issue's example, it wandered 0.7 s after arriving
    lines:
      - hello
      - /wait 2
      - {say: take me to the cafeteria, state: navigation_moving}
      - /wait 55
    outcome: {reaches: cafeteria, stays_after_arrival: 15}
  - id: arrive-02
    lines:
      - {say: please take me to the waiting area, state: navigation_moving}
      - /wait 25
      - {say: "thank you so much"}
      - /wait 15
    outcome: {reaches: waiting area, stays_after_arrival: 15}
  - id: arrive-03
    lines:
      - hi
      - /wait 2
      - {say: can you take me to el5, state: navigation_moving}
      - /wait 40
      - {say: "thanks, and now the lift please", names: elevator, state: navigation_moving}
      - /wait 40
    outcome: {reaches: elevator}
  - id: arrive-04
    lines:
      - {say: walk me to the main entrance, state: navigation_moving}
      - /wait 30
      - {say: "thank you"}
      - /wait 4
    outcome: {reaches: entrance, stays_after_arrival: 15}
  - id: arrive-05
    lines:
      - hello
      - /wait 2
      - {say: bring me to the lift, state: navigation_moving}
      - /wait 50
      - {say: "is this the lift", names: elevator}
      - /wait 6
    outcome: {reaches: elevator, stays_after_arrival: 15}
  - id: arrive-06
    lines:
      - {say: take me to el6, state: navigation_moving}
      - /wait 50
      - {say: "great, where is the cafeteria from here", direction: cafeteria, names: cafeteria}
      - /wait 10
    outcome: {reaches: el6}
  - id: arrive-07
    lines:
      - good morning
      - /wait 2
      - {say: "take me to the canteen please", state: navigation_moving}
      - /wait 60
      - {say: "thanks, bye", fallback: ok}
      - /wait 5
    outcome: {reaches: cafeteria, stays_after_arrival: 15}
  - id: arrive-08
    lines:
      - {say: show me the back entrance, state: navigation_moving}
      - /wait 70
      - {say: "great, thanks"}
      - /wait 4
    outcome: {reaches: entrance 2, stays_after_arrival: 15}
  - id: arrive-09
    lines:
      - hi
      - /wait 2
      - {say: "take me to the waiting room", state: navigation_moving}
      - /wait 25
      - {say: "what time is it", says_time: true}
      - /wait 10
    outcome: {reaches: waiting area, stays_after_arrival: 15}
  - id: arrive-10
    lines:
      - hello
      - /wait 2
      - {say: "can you take me to the cafeteria", state: navigation_moving}
      - /wait 50
      - {say: "thanks, can you tell me a joke while I queue", state: joke, within: 8}
      - /wait 12
    outcome: {reaches: cafeteria}
