# Voluntary disruptions (node drains, upgrades) take at most one planner
# replica at a time; a lost replica only costs its maps' warm fields.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: relayplan
  labels:
    app.kubernetes.io/name: relayplan
    app.kubernetes.io/component: planner
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: relayplan
      app.kubernetes.io/component: planner
