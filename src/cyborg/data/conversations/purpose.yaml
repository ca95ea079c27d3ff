# Places known by what they are for: food and coffee (cafeteria), sitting and waiting
# (waiting area), upstairs (elevator), reception (information desk).
topic: purpose
conversations:
  - id: purpose-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: i need something to eat where can i go, names: cafeteria}
      - /wait 10
      - {say: "can you take me there", state: navigation_moving}
      - /wait 60
    outcome: {reaches: cafeteria}
  - id: purpose-02
    lines:
      - {say: where can i get a coffee around here, names: cafeteria, direction: cafeteria}
      - /wait 10
      - {say: "thanks, I'll go myself"}
      - /wait 5
  - id: purpose-03
    lines:
      - hi
      - /wait 2
      - {say: how do i get upstairs, names: elevator}
      - /wait 10
      - {say: yes please, state: navigation_moving}
      - /wait 60
    outcome: {reaches: elevator}
  - id: purpose-04
    lines:
      - {say: can you bring me somewhere i can sit and wait, names: waiting area, state: navigation_moving, within: 12}
      - /wait 40
      - {say: "lovely, thanks"}
      - /wait 4
    outcome: {reaches: waiting area}
  - id: purpose-05
    lines:
      - hello
      - /wait 2
      - {say: i have an appointment at reception can you walk me there, names: information desk}
      - /wait 10
      - {say: "oh, so this is it?"}
      - /wait 5
  - id: purpose-06
    lines:
      - {say: "I'm starving, is there anywhere to have lunch", names: cafeteria}
      - /wait 10
      - {say: "how far is it", mentions: [m, metres, meters]}
      - /wait 8
  - id: purpose-07
    lines:
      - good morning
      - /wait 2
      - {say: my office is on the third floor how do i get up there, names: elevator}
      - /wait 10
      - {say: "no thanks, I know the way now"}
      - /wait 5
  - id: purpose-08
    lines:
      - {say: "is there a place where I can sit down for a bit", names: waiting area}
      - /wait 10
      - {say: "yes, take me there please", state: navigation_moving}
      - /wait 40
    outcome: {reaches: waiting area}
  - id: purpose-09
    lines:
      - hi
      - /wait 2
      - {say: where can i grab a sandwich, names: cafeteria}
      - /wait 10
      - {say: "lovely, thank you"}
      - /wait 5
  - id: purpose-10
    lines:
      - {say: "I need to take the lift to the second floor", names: elevator}
      - /wait 10
      - {say: "yes, show me", state: navigation_moving}
      - /wait 60
    outcome: {reaches: elevator}
  - id: purpose-11
    lines:
      - hello
      - /wait 2
      - {say: "where do I check in for my meeting", names: information desk}
      - /wait 10
      - {say: thanks}
      - /wait 5
  - id: purpose-12
    lines:
      - {say: "I'd love a cup of tea, where can I get one", names: cafeteria}
      - /wait 10
      - {say: "can you walk me there", state: navigation_moving}
      - /wait 60
    outcome: {reaches: cafeteria}
  - id: purpose-13
    lines:
      - hey there
      - /wait 2
      - {say: "my friend is late, where can I wait for him", names: waiting area}
      - /wait 10
      - {say: "no, I'll find it"}
      - /wait 5
  - id: purpose-14
    lines:
      - {say: "where can I charge my phone", fallback: ok}
      - /wait 6
      - {say: "ok, and where can I eat something", names: cafeteria}
      - /wait 10
