# The ground station's learner service (launch/ground_station.yaml): keeps the last transition
# model and policy field it published and republishes them (latched) when it starts, so a
# restarted ground station serves the drone what it had (paths relative to this file).
persist_dir: ../state/learner
