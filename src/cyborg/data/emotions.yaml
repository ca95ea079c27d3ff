# The emotion table of the cyborg's emotion system (thesis table 2.2, Mehrabian PAD values).
#
# Replace it with your own file: `EmotionSystem(node, config=load_config("my.yaml"))`.
# Keys:
#   decay_rate         r of E_next = E + dE - r*E*|E| (thesis: 0.15)
#   default_threshold  radius (Euclidean, in PAD) within which a point carries an
#                      emotion's name; an emotion may set its own `threshold`
#   max_delta          feedback components beyond this magnitude are refused as absurd
#   time_decay_period  seconds between decay steps without feedback; null = off
#                      (the thesis decays only when feedback arrives)
#   history_size       PAD samples kept for plots
#
# Three values here differ from Mehrabian's published ones (his: curious D -0.01,
# inhibited D -0.41, loved P 0.87): this is the thesis's table, kept on purpose.
schema: 1
decay_rate: 0.15
default_threshold: 0.4
max_delta: 2.0
time_decay_period: null
history_size: 1000
emotions:
  angry:       {pleasure: -0.51, arousal:  0.59, dominance:  0.25}
  bored:       {pleasure: -0.65, arousal: -0.62, dominance: -0.33}
  curious:     {pleasure:  0.22, arousal:  0.62, dominance: -0.10}
  dignified:   {pleasure:  0.55, arousal:  0.22, dominance:  0.61}
  elated:      {pleasure:  0.50, arousal:  0.42, dominance:  0.23}
  inhibited:   {pleasure: -0.54, arousal: -0.04, dominance: -0.33}
  puzzled:     {pleasure: -0.41, arousal:  0.48, dominance: -0.33}
  loved:       {pleasure:  0.89, arousal:  0.54, dominance: -0.18}
  unconcerned: {pleasure: -0.13, arousal: -0.41, dominance:  0.08}
