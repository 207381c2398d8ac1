apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: swinging-spring
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: swinging-spring
