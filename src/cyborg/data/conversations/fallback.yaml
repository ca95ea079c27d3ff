# Lines the robot cannot understand: a short varied reply (about 8 words at most) that
# names one thing it can do, and the visitor's next line is answered in time.
topic: fallback
conversations:
  - id: fallback-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: purple monkey dishwasher, fallback: ok, max_words: 9}
      - /wait 1
      - {say: where is the cafeteria, direction: cafeteria, names: cafeteria}
      - /wait 10
  - id: fallback-02
    lines:
      - hello
      - /wait 2
      - {say: the quantum flux is misaligned, fallback: ok, max_words: 9}
      - /wait 1
      - {say: what is your name, mentions: [cyborg]}
      - /wait 5
  - id: fallback-03
    lines:
      - hi
      - /wait 2
      - {say: bananas are yellow, fallback: ok, max_words: 9}
      - /wait 2
      - {say: "sorry, what can you do", max_words: 30}
      - /wait 8
  - id: fallback-04
    lines:
      - good morning
      - /wait 2
      - {say: "my cat likes jazz", fallback: ok, max_words: 9}
      - /wait 2
      - {say: "I mean, take me to el6", names: el6, state: navigation_moving}
      - /wait 60
    outcome: {reaches: el6}
  - id: fallback-05
    lines:
      - hello
      - /wait 2
      - {say: "asdf qwerty", fallback: ok, max_words: 9}
      - /wait 2
      - {say: "oops, wrong button", fallback: ok, max_words: 9}
      - /wait 2
      - {say: "where is the lift", names: elevator}
      - /wait 10
  - id: fallback-06
    lines:
      - hi
      - /wait 2
      - {say: "do you think it will snow at christmas", fallback: ok, max_words: 9}
      - /wait 3
      - {say: "never mind, bye", fallback: ok}
      - /wait 5
  - id: fallback-07
    lines:
      - hey
      - /wait 2
      - {say: "what is the capital of peru", fallback: ok, max_words: 9}
      - /wait 3
      - {say: "ok, what time is it then", says_time: true}
      - /wait 5
  - id: fallback-08
    lines:
      - hello
      - /wait 2
      - {say: "blue is my favourite colour", fallback: ok, max_words: 9}
      - /wait 2
      - {say: "how are you feeling", max_words: 25}
      - /wait 6
