# The everyday lines around a visit: greetings, thanks, goodbyes, declining an offer,
# places the robot does not know, jokes and music asked for by name.
topic: everyday
conversations:
  - id: everyday-01
    lines:
      - hello
      - /wait 2
      - {say: "take me to the cafeteria", state: navigation_moving}
      - /wait 50
    outcome: {reaches: cafeteria}
  - id: everyday-02
    lines:
      - {say: good morning}
      - /wait 3
      - {say: "where is the library", fallback: ok}
      - /wait 6
      - {say: "ok, never mind then, bye", fallback: ok}
      - /wait 5
  - id: everyday-03
    lines:
      - hi
      - /wait 2
      - {say: tell me a joke, state: joke}
      - /wait 15
      - {say: "haha, thanks", fallback: ok}
      - /wait 4
  - id: everyday-04
    lines:
      - hello
      - /wait 2
      - {say: play some music, state: music}
      - /wait 10
      - {say: "stop", state: conversation}
      - /wait 5
  - id: everyday-05
    lines:
      - {say: "hello, can you take me to el6", state: navigation_moving}
      - /wait 60
      - {say: "thank you robot"}
      - /wait 4
    outcome: {reaches: el6}
  - id: everyday-06
    lines:
      - hey
      - /wait 2
      - {say: "where is the toilet", fallback: ok}
      - /wait 6
      - {say: "ok, where is the cafeteria then", names: cafeteria}
      - /wait 10
  - id: everyday-07
    lines:
      - hello
      - /wait 2
      - {say: "go to entrance 2", state: navigation_moving}
      - /wait 10
      - {say: "stop", state: conversation}
      - /wait 5
    outcome: {never_reaches: entrance 2}
  - id: everyday-08
    lines:
      - hi
      - /wait 2
      - {say: "thank you, you are very helpful"}
      - /wait 4
      - {say: "goodbye", fallback: ok}
      - /wait 5
  - id: everyday-09
    lines:
      - {say: "good afternoon robot"}
      - /wait 3
      - {say: "what do you think of el6", names: el6}
      - /wait 6
  - id: everyday-10
    lines:
      - hello
      - /wait 2
      - {say: "where is room 101", fallback: ok}
      - /wait 6
      - {say: "hmm, then take me to the information desk", names: information desk}
      - /wait 10
  - id: everyday-11
    lines:
      - hi there
      - /wait 2
      - {say: "take me to the main entrance", state: navigation_moving}
      - /wait 30
      - {say: "thanks a lot"}
      - /wait 4
    outcome: {reaches: entrance}
  - id: everyday-12
    lines:
      - hello
      - /wait 2
      - {say: "where is el5", names: el5}
      - /wait 8
      - {say: "no", no_question_for: 10}
      - /wait 12
    outcome: {never_reaches: el5}
  - id: everyday-13
    lines:
      - {say: "hello, what can you do", max_words: 30}
      - /wait 8
      - {say: "tell me a joke please", state: joke}
      - /wait 15
  - id: everyday-14
    lines:
      - good morning
      - /wait 2
      - {say: "where is the parking lot", fallback: ok}
      - /wait 6
      - {say: "where is the main entrance then", direction: entrance, names: entrance}
      - /wait 10
