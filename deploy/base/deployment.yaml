apiVersion: apps/v1
kind: Deployment
metadata:
  name: swinging-spring
spec:
  replicas: 2
  revisionHistoryLimit: 5
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: swinging-spring
  template:
    metadata:
      labels:
        app.kubernetes.io/name: swinging-spring
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: "/metrics"
    spec:
      # A 5 s preStop pause lets the endpoints controller take the pod out of
      # the Service first; then SIGTERM → /readyz 503 draining, serving for
      # 3 s (SPRING_SHUTDOWN_DELAY_MS), then in-flight requests drain for up
      # to 20 s (SPRING_SHUTDOWN_GRACE_MS): 28 s in all.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 65532
        runAsGroup: 65532
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: swinging-spring
      containers:
        - name: swinging-spring
          image: swinging-spring:0.1.0
          imagePullPolicy: IfNotPresent
          args: ["serve"]
          envFrom:
            - configMapRef:
                name: swinging-spring
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            initialDelaySeconds: 2
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            preStop:
              sleep:
                seconds: 5
          # Sized from BENCHMARKS.md: ~8 MB at rest, ~52 MB peak under 64
          # concurrent connections including 7.8 MB /map bodies; one core
          # serves ~40 000 /precession requests per second.
          resources:
            requests:
              cpu: 250m
              memory: 64Mi
            limits:
              cpu: "2"
              memory: 256Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            privileged: false
            capabilities:
              drop: ["ALL"]
