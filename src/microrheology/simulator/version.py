"""The simulator's results version: part of every campaign content key (``campaign.tasks``).

Bump it when a change to the simulator changes what a state point produces (not for refactors or
speed-ups that keep the statistics), so that stale cached runs are redone.
"""
#: "1" first campaign; "2" resting-contact floor (``min_bounce``) for pushed intruder contacts
SIMULATOR_VERSION = "2"
