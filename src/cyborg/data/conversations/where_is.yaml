# "Where is X": the place, its distance and a direction from the robot's heading, the
# landmarks on the route, then an offer to lead.
topic: where_is
conversations:
  - id: where-01
    about: the issue's example
    lines:
      - hello
      - /wait 2
      - {say: where is el6, direction: el6, names: el6}
      - /wait 10
      - {say: "no thanks, I'll find it"}
      - /wait 10
    outcome: {never_reaches: el6}
  - id: where-02
    lines:
      - {say: where is the cafeteria, direction: cafeteria, names: cafeteria}
      - /wait 10
      - {say: "ok, thank you"}
      - /wait 5
  - id: where-03
    lines:
      - hi
      - /wait 2
      - {say: "excuse me, where is the lift", direction: elevator, names: elevator}
      - /wait 10
      - {say: yes please show me, state: navigation_moving}
      - /wait 60
    outcome: {reaches: elevator}
  - id: where-04
    lines:
      - {say: "how do I get to el5", direction: el5, names: el5}
      - /wait 10
      - {say: "can you take me", state: navigation_moving}
      - /wait 50
    outcome: {reaches: el5}
  - id: where-05
    lines:
      - good morning
      - /wait 2
      - {say: where can I find the waiting area, direction: waiting area, names: waiting area}
      - /wait 10
      - {say: "no, that's fine"}
      - /wait 5
  - id: where-06
    lines:
      - {say: which way is the main entrance, direction: entrance, names: entrance}
      - /wait 10
      - {say: thanks}
      - /wait 5
  - id: where-07
    lines:
      - hello
      - /wait 2
      - {say: "where's entrance 2", direction: entrance 2, names: entrance 2}
      - /wait 10
      - {say: "yes", state: navigation_moving}
      - /wait 70
    outcome: {reaches: entrance 2}
  - id: where-08
    lines:
      - {say: is el6 far from here, direction: el6, names: el6}
      - /wait 10
      - {say: "no, I'll walk there myself, thanks"}
      - /wait 5
  - id: where-09
    about: asked while it wanders
    lines:
      - /wait 6
      - {say: "excuse me robot, where is the canteen", direction: cafeteria, names: cafeteria}
      - /wait 10
      - {say: "great, thank you"}
      - /wait 5
  - id: where-10
    lines:
      - hi
      - /wait 2
      - {say: where is the elevator, direction: elevator, names: elevator}
      - /wait 10
      - {say: and where is the cafeteria, direction: cafeteria, names: cafeteria}
      - /wait 10
  - id: where-11
    lines:
      - {say: "could you tell me where el5 is", direction: el5, names: el5}
      - /wait 10
      - {say: "sure, lead the way", state: navigation_moving}
      - /wait 50
    outcome: {reaches: el5}
  - id: where-12
    lines:
      - hello there
      - /wait 2
      - {say: "I'm looking for the back entrance", direction: entrance 2, names: entrance 2}
      - /wait 10
      - {say: "no need, thanks"}
      - /wait 5
  - id: where-13
    about: after a trip, asked from a new place
    lines:
      - {say: take me to the cafeteria, state: navigation_moving}
      - /wait 60
      - {say: "thanks, and where is el6 from here", direction: el6, names: el6}
      - /wait 10
  - id: where-14
    lines:
      - good afternoon
      - /wait 2
      - {say: in which direction is the waiting room, direction: waiting area, names: waiting area}
      - /wait 10
      - {say: "ok, I see it"}
      - /wait 5
  - id: where-15
    lines:
      - {say: "do you know where the front door is", direction: entrance, names: entrance}
      - /wait 10
      - {say: "yes please take me there", state: navigation_moving}
      - /wait 40
    outcome: {reaches: entrance}
  - id: where-16
    lines:
      - hey
      - /wait 2
      - {say: where is el 6 please, direction: el6, names: el6}
      - /wait 10
      - {say: how far is that, mentions: [m, metres, meters]}
      - /wait 8
  - id: where-17
    lines:
      - {say: "where is the charging station", direction: home, names: home}
      - /wait 10
      - {say: "just curious, thanks"}
      - /wait 5
  - id: where-18
    lines:
      - hello
      - /wait 2
      - {say: "can you tell me the way to the cafe", direction: cafeteria, names: cafeteria}
      - /wait 10
      - {say: "no, I'll go alone"}
      - /wait 10
    outcome: {never_reaches: cafeteria}
  - id: where-19
    about: asked on arrival somewhere else
    lines:
      - {say: take me to el5, state: navigation_moving}
      - /wait 50
      - {say: where is the lift from here, direction: elevator, names: elevator}
      - /wait 10
  - id: where-20
    lines:
      - hi
      - /wait 2
      - {say: where is the information desk, names: information desk}
      - /wait 8
      - {say: where is the second entrance, direction: entrance 2, names: entrance 2}
      - /wait 10
