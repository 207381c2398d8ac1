apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: swinging-spring
resources:
  - namespace.yaml
  - ../../base
images:
  - name: swinging-spring
    newName: registry.example.com/swinging-spring
    newTag: "0.1.0"
patches:
  - target:
      kind: Deployment
      name: swinging-spring
    patch: |-
      - op: replace
        path: /spec/replicas
        value: 3
  - target:
      kind: HorizontalPodAutoscaler
      name: swinging-spring
    patch: |-
      - op: replace
        path: /spec/minReplicas
        value: 3
      - op: replace
        path: /spec/maxReplicas
        value: 20
  - target:
      kind: PodDisruptionBudget
      name: swinging-spring
    patch: |-
      - op: replace
        path: /spec/minAvailable
        value: 2
