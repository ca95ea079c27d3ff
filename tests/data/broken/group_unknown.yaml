# the fragment extends a group no file defines
initial: idle
include: [fragments/extends_fre_to_talk.yaml]
groups:
  free_to_talk: [idle]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
