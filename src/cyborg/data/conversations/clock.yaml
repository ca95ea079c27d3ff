# "What time is it", "what day is it": from the robot's (simulated) clock.
topic: clock
conversations:
  - id: clock-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: what time is it, says_time: true}
      - /wait 5
      - {say: thanks}
      - /wait 3
  - id: clock-02
    lines:
      - {say: what day is it today, says_day: true}
      - /wait 5
      - {say: "and the time", says_time: true}
      - /wait 5
  - id: clock-03
    lines:
      - /time 14:35
      - hi
      - /wait 2
      - {say: "do you know what time it is", says_time: true}
      - /wait 5
      - {say: "oh no I'm late, where is el6", direction: el6, names: el6}
      - /wait 10
  - id: clock-04
    lines:
      - good morning
      - /wait 2
      - {say: "excuse me, have you got the time", says_time: true}
      - /wait 5
      - {say: cheers}
      - /wait 3
  - id: clock-05
    lines:
      - /time 11:50
      - {say: "what's the time please", says_time: true}
      - /wait 5
      - {say: "is the cafeteria open for lunch yet", names: cafeteria}
      - /wait 8
  - id: clock-06
    lines:
      - hello
      - /wait 2
      - {say: "which day of the week is it", says_day: true}
      - /wait 5
      - {say: "thank you, bye"}
      - /wait 5
  - id: clock-07
    lines:
      - /time 16:05
      - {say: what time is it now, says_time: true}
      - /wait 4
      - {say: "and what day", says_day: true}
      - /wait 4
  - id: clock-08
    lines:
      - hey
      - /wait 2
      - {say: "tell me the time", says_time: true}
      - /wait 5
      - {say: "take me to the main entrance", state: navigation_moving}
      - /wait 40
    outcome: {reaches: entrance}
