# The embedded default scene (what `make run` runs): config/config.yaml holds its values.
scene: demo
