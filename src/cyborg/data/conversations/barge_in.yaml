# Barge-in: the visitor speaks while the robot is still talking; the new line cuts the
# robot's sentence and is answered within 2 s, and nothing said is lost.
# (Added after the first split; split the same way, no earlier assignment moved.)
topic: barge_in
conversations:
  - id: barge-01
    lines:
      - hello
      - /wait 2
      - {say: what can you do, max_words: 30}
      - {say: "sorry, where is the lift", names: elevator, direction: elevator}
      - /wait 10
  - id: barge-02
    lines:
      - {say: tell me about yourself, mentions: [cyborg, robot, guide]}
      - {say: "actually, what time is it", says_time: true}
      - /wait 6
  - id: barge-03
    lines:
      - hi
      - /wait 2
      - /event weather_tell
      - {say: "take me to el5 please", state: navigation_moving}
      - /wait 50
    outcome: {reaches: el5}
  - id: barge-04
    lines:
      - hello
      - /wait 2
      - {say: where is el6, names: el6}
      - {say: "no, I mean el5", names: el5}
      - /wait 10
  - id: barge-05
    lines:
      - {say: "hello, take me to the cafeteria", state: navigation_moving}
      - /wait 50
      - {say: "thanks", fallback: ok}
      - /wait 4
    outcome: {reaches: cafeteria}
  - id: barge-06
    lines:
      - hello
      - /wait 2
      - {say: stop}
      - {say: "where is the waiting area", names: waiting area, direction: waiting area}
      - /wait 10
  - id: barge-07
    lines:
      - hey
      - /wait 2
      - {say: "blah blah blah", fallback: ok, max_words: 9}
      - {say: "how are you", max_words: 25}
      - /wait 6
  - id: barge-08
    lines:
      - {say: "take me to the waiting room", state: navigation_moving}
      - /wait 18
      - {say: "is this the waiting room", names: waiting area}
      - {say: "thank you", fallback: ok}
      - /wait 6
    outcome: {reaches: waiting area}
