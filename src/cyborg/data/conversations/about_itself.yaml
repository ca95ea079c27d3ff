# Questions about the robot itself: what it does and why, how it feels, its name, what it
# can do. Short and varied answers, never the fallback.
topic: about_itself
conversations:
  - id: self-01
    about: the issue's examples
    lines:
      - hello
      - /wait 2
      - {say: what are you doing right now, max_words: 25}
      - /wait 6
      - {say: how are you feeling, max_words: 25}
      - /wait 6
      - {say: how old are you, max_words: 25}
      - /wait 6
  - id: self-02
    lines:
      - {say: what is your name, mentions: [cyborg]}
      - /wait 5
      - {say: "nice name, what can you do", max_words: 30}
      - /wait 8
  - id: self-03
    lines:
      - /wait 6
      - {say: "hey, why are you driving around", max_words: 25}
      - /wait 6
      - {say: "are you bored", max_words: 25}
      - /wait 6
  - id: self-04
    lines:
      - hi
      - /wait 2
      - {say: "how are you today", max_words: 25}
      - /wait 6
      - {say: "glad to hear it", fallback: ok}
      - /wait 4
  - id: self-05
    lines:
      - {say: who are you, mentions: [cyborg, robot, guide]}
      - /wait 6
      - {say: "what are you for", max_words: 30}
      - /wait 6
  - id: self-06
    lines:
      - hello
      - /wait 2
      - {say: "are you happy", max_words: 25}
      - /wait 6
      - {say: "what makes you happy", fallback: ok}
      - /wait 6
  - id: self-07
    lines:
      - {say: "can you help me", max_words: 30}
      - /wait 6
      - {say: "where is the lift", names: elevator, direction: elevator}
      - /wait 10
  - id: self-08
    lines:
      - good afternoon
      - /wait 2
      - {say: "what's going on, what are you up to", max_words: 25}
      - /wait 6
      - {say: "ok, carry on", fallback: ok}
      - /wait 4
  - id: self-09
    lines:
      - {say: "do you have a name", mentions: [cyborg]}
      - /wait 5
      - {say: "how do you feel, cyborg", max_words: 25}
      - /wait 6
  - id: self-10
    lines:
      - hey robot
      - /wait 2
      - {say: "what can you help me with", max_words: 30}
      - /wait 8
      - {say: "tell me a joke", state: joke}
      - /wait 15
  - id: self-11
    about: why, after a trip of its own
    lines:
      - /wait 8
      - {say: "why are you moving", max_words: 25}
      - /wait 6
      - {say: "where are you going", fallback: ok}
      - /wait 6
  - id: self-12
    lines:
      - hello
      - /wait 2
      - {say: "are you a real robot", fallback: ok, max_words: 15}
      - /wait 5
      - {say: "what's your name then", mentions: [cyborg]}
      - /wait 5
  - id: self-13
    lines:
      - {say: "how's it going", max_words: 25}
      - /wait 5
      - {say: "what are you doing here", max_words: 25}
      - /wait 6
  - id: self-14
    lines:
      - hi
      - /wait 2
      - {say: "what are you able to do", max_words: 30}
      - /wait 8
      - {say: "play some music", state: music}
      - /wait 10
