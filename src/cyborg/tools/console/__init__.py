"""The terminal command tool (`cyborg console`): the thesis's fields and controls, on textual."""
