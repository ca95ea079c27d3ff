# More ways of asking: polite forms, opinions, place names said as words.
topic: request_forms
conversations:
  - id: forms-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: would you mind taking me to el five, names: el5, state: navigation_moving}
      - /wait 50
    outcome: {reaches: el5}
  - id: forms-02
    lines:
      - {say: is the cafeteria any good, names: cafeteria}
      - /wait 8
      - {say: "ok, take me there then", state: navigation_moving}
      - /wait 60
    outcome: {reaches: cafeteria}
  - id: forms-03
    lines:
      - hi
      - /wait 2
      - {say: what do you reckon about the canteen, names: cafeteria}
      - /wait 8
      - {say: "fair enough, thanks"}
      - /wait 4
  - id: forms-04
    lines:
      - {say: "could you possibly show me to el six", names: el6, state: navigation_moving}
      - /wait 70
      - {say: "much obliged"}
      - /wait 4
    outcome: {reaches: el6}
  - id: forms-05
    lines:
      - good morning
      - /wait 2
      - {say: "I'd like to go to the waiting area if that's ok", names: waiting area, state: navigation_moving}
      - /wait 40
    outcome: {reaches: waiting area}
  - id: forms-06
    lines:
      - {say: "let's head to the lift", names: elevator, state: navigation_moving}
      - /wait 60
      - {say: "cheers"}
      - /wait 4
    outcome: {reaches: elevator}
  - id: forms-07
    lines:
      - hello
      - /wait 2
      - {say: "do you like el6", names: el6}
      - /wait 6
      - {say: "what about the cafeteria", names: cafeteria}
      - /wait 6
  - id: forms-08
    lines:
      - {say: "would you be so kind as to walk me to the main entrance", names: entrance, state: navigation_moving}
      - /wait 40
      - {say: "thank you kindly"}
      - /wait 4
    outcome: {reaches: entrance}
  - id: forms-09
    lines:
      - hey
      - /wait 2
      - {say: "is it nice in the waiting room", names: waiting area}
      - /wait 6
      - {say: "alright, thanks"}
      - /wait 4
  - id: forms-10
    lines:
      - {say: "can I follow you to entrance two", names: entrance 2, state: navigation_moving}
      - /wait 70
      - {say: "thanks, bye", fallback: ok}
      - /wait 4
    outcome: {reaches: entrance 2}
  - id: forms-11
    lines:
      - hi
      - /wait 2
      - {say: "I need to be in el5 in five minutes, help", names: el5}
      - /wait 8
      - {say: "yes lead the way", state: navigation_moving}
      - /wait 50
    outcome: {reaches: el5}
  - id: forms-12
    lines:
      - {say: "what's your opinion of the elevator", names: elevator}
      - /wait 6
      - {say: "ha, ok"}
      - /wait 4
