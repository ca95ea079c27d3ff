# The robot's own questions hear their answers: a request matching the offer is a yes;
# anything else said during a question goes to the understanding and is answered.
# (`/event NAME` stands in for the motivator choosing that question.)
topic: offers
conversations:
  - id: offer-01
    about: the issue's example, a joke asked for during the joke offer
    lines:
      - hello
      - /wait 2
      - /event joke_tell
      - /wait 4
      - {say: tell me a joke}
      - /wait 15
  - id: offer-02
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - /event simon_says_play
      - /wait 1
      - {say: what is your name, mentions: [cyborg]}
      - /wait 8
  - id: offer-03
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - /event follower_follow
      - /wait 1
      - {say: you are useless, fallback: ok}
      - /wait 8
  - id: offer-04
    lines:
      - hi
      - /wait 2
      - /event weather_tell
      - /wait 2
      - {say: "where is the cafeteria", names: cafeteria, direction: cafeteria}
      - /wait 10
  - id: offer-05
    lines:
      - hello
      - /wait 2
      - /event selfie_take
      - /wait 2
      - {say: "no thanks, but can you take me to el5", names: el5, state: navigation_moving}
      - /wait 50
    outcome: {reaches: el5}
  - id: offer-06
    lines:
      - hello
      - /wait 2
      - /event joke_tell
      - /wait 2
      - {say: "yes, go on then"}
      - /wait 12
      - {say: "haha, that was a good one", fallback: ok}
      - /wait 5
  - id: offer-07
    lines:
      - hey
      - /wait 2
      - /event simon_says_play
      - /wait 2
      - {say: "what time is it", says_time: true}
      - /wait 6
  - id: offer-08
    lines:
      - hello
      - /wait 2
      - /event follower_follow
      - /wait 2
      - {say: "no, I'd rather you took me to the waiting area", names: waiting area, state: navigation_moving}
      - /wait 40
    outcome: {reaches: waiting area}
  - id: offer-09
    lines:
      - hi
      - /wait 2
      - /event weather_tell
      - /wait 2
      - {say: "how are you feeling", max_words: 25}
      - /wait 6
  - id: offer-10
    lines:
      - hello
      - /wait 2
      - /event simon_says_play
      - /wait 2
      - {say: "sure, let's play simon says"}
      - /wait 10
  - id: offer-11
    lines:
      - good morning
      - /wait 2
      - /event joke_tell
      - /wait 2
      - {say: "stop", no_question_for: 15}
      - /wait 18
  - id: offer-12
    lines:
      - hello
      - /wait 2
      - /event selfie_take
      - /wait 2
      - {say: "what can you do", max_words: 30}
      - /wait 8
