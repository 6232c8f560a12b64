# utto_pipelines: each pipeline composes the core and io from one config struct.
