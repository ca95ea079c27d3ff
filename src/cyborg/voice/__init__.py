"""Voice: the robot hears people (speech recognition) and speaks through its speaker.

`audio` reads and prepares sound, `vad` finds where speech is, `vocabulary` builds
the recogniser's grammar from what the robot understands, `backends` are the
recognisers (pocketsphinx by default, vosk or faster-whisper from a model folder),
`listener` ties them into a path from audio to what the robot understood, and
`module` is the node that publishes it on `/text_from_speech`. See docs/voice.md.
"""
