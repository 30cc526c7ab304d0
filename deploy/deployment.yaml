# relayplan-server replicas (DESIGN.md "Scale-out"). Identical and stateless:
# the field and map caches are soft state, so any replica can serve any call;
# the load balancer (nginx/ or haproxy/) hashes x-map-digest so that one map's
# fields stay warm on one replica.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: relayplan
  labels:
    app.kubernetes.io/name: relayplan
    app.kubernetes.io/component: planner
spec:
  replicas: 3
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: relayplan
      app.kubernetes.io/component: planner
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: relayplan
        app.kubernetes.io/component: planner
      annotations:
        # Plain Prometheus scrape annotations (no ServiceMonitor / operator needed).
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM drain, no preStop hook: the server reports NOT_SERVING at once
      # (readiness fails, the endpoint goes), keeps accepting calls for
      # --drain_delay_s while balancers and clients notice, then gives in-flight
      # calls --drain_grace_s and exits 0. The grace period must exceed
      # drain_delay + drain_grace (5 + 20 = 25 s) with a margin. The readiness
      # probe (2 s x 2) notices NOT_SERVING inside the 5 s drain delay.
      terminationGracePeriodSeconds: 40
      enableServiceLinks: false
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: relayplan
              app.kubernetes.io/component: planner
      containers:
        - name: relayplan-server
          image: relayplan:dev
          imagePullPolicy: IfNotPresent
          args:
            - --listen=0.0.0.0:50051
            - --metrics_listen=0.0.0.0:9464
            - --log_json
            - --drain_delay_s=5
            - --drain_grace_s=20
            # Field cache: keep it well inside the memory limit below (the map
            # cache, --map_cache_bytes, defaults to 256 MiB on top).
            - --cache_bytes=805306368
            - --max_concurrent_solves=2
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # Native gRPC probes (Kubernetes >= 1.24) call grpc.health.v1 Check.
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 1
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 2
            successThreshold: 1
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          resources:
            requests:
              cpu: "2"
              memory: 1536Mi
            limits:
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            privileged: false
            runAsNonRoot: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
