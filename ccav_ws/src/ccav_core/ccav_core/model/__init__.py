"""The road, radio and scenario model: G_road, network loaders (SUMO, Nav2), scenario files, the
radio model, road paths.
"""
