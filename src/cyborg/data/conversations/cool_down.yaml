# A motivator that does not nag: after "stop", "no" or "bye" a cool-down without questions,
# and no question right after the robot's own sentence.
topic: cool_down
conversations:
  - id: cool-01
    about: the issue's example, stop and then the weather question 2 s later
    lines:
      - hello
      - /wait 2
      - {say: stop, no_question_for: 15}
      - /wait 20
  - id: cool-02
    lines:
      - hi
      - /wait 2
      - /event joke_tell
      - /wait 2
      - {say: "no", no_question_for: 15}
      - /wait 20
  - id: cool-03
    lines:
      - hello
      - /wait 2
      - {say: "please be quiet", no_question_for: 15}
      - /wait 20
  - id: cool-04
    lines:
      - good morning
      - /wait 2
      - {say: "bye", fallback: ok, no_question_for: 15}
      - /wait 20
  - id: cool-05
    lines:
      - hello
      - /wait 2
      - /event weather_tell
      - /wait 2
      - {say: "no thank you", no_question_for: 15}
      - /wait 20
  - id: cool-06
    lines:
      - hey
      - /wait 2
      - {say: "where is el6", names: el6}
      - /wait 8
      - {say: "no thanks", no_question_for: 15}
      - /wait 20
    outcome: {never_reaches: el6}
  - id: cool-07
    lines:
      - hello
      - /wait 2
      - /event simon_says_play
      - /wait 2
      - {say: "wait", no_question_for: 15}
      - /wait 20
  - id: cool-08
    lines:
      - hi there
      - /wait 2
      - {say: "thanks, that's all, goodbye", fallback: ok, no_question_for: 15}
      - /wait 20
  - id: cool-09
    lines:
      - hello
      - /wait 2
      - /event selfie_take
      - /wait 2
      - {say: "not now please", no_question_for: 15}
      - /wait 20
  - id: cool-10
    about: a question long after a stop is fine again, but not within the cool-down
    lines:
      - hello
      - /wait 2
      - {say: "stop talking", no_question_for: 15}
      - /wait 10
      - {say: "ok, what can you do", max_words: 30}
      - /wait 8
