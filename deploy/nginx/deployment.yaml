# The map-affinity gRPC balancer (nginx 1.22, config from deploy/nginx/nginx.conf
# through kustomize's configMapGenerator, so a config change rolls the pods).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: relayplan-lb
  labels:
    app.kubernetes.io/name: relayplan
    app.kubernetes.io/component: lb
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: relayplan
      app.kubernetes.io/component: lb
  template:
    metadata:
      labels:
        app.kubernetes.io/name: relayplan
        app.kubernetes.io/component: lb
    spec:
      terminationGracePeriodSeconds: 30
      enableServiceLinks: false
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 101     # the "nginx" user of the official image
        runAsGroup: 101
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: nginx
          image: docker.io/library/nginx:1.22.1
          imagePullPolicy: IfNotPresent
          # Bypasses the image's docker-entrypoint.sh (it rewrites /etc/nginx,
          # which is read-only here). Consistent hashing makes every nginx
          # replica pick the same planner for a digest.
          command: ["nginx", "-e", "stderr", "-c", "/etc/nginx/relayplan/nginx.conf"]
          ports:
            - name: grpc
              containerPort: 8080
              protocol: TCP
            - name: health
              containerPort: 8081
              protocol: TCP
          readinessProbe:
            httpGet:
              path: /healthz
              port: health
            periodSeconds: 5
          livenessProbe:
            httpGet:
              path: /healthz
              port: health
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests:
              cpu: 250m
              memory: 64Mi
            limits:
              memory: 256Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            privileged: false
            runAsNonRoot: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/nginx/relayplan
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: config
          configMap:
            name: relayplan-lb-nginx
        - name: tmp
          emptyDir:
            sizeLimit: 256Mi
