# A sweep as a Kubernetes Indexed Job: one pod per shard, each running
# `sweep --shard auto` (Kubernetes sets JOB_COMPLETION_INDEX, 0-based; the
# count is --shards, which must equal `completions`). Lines go to the
# shared volume of pvc.yaml, one file per index; a pod that dies restarts
# (restartPolicy: OnFailure) and --resume runs only what its file lacks.
#   kubectl apply -f examples/k8s/pvc.yaml -f examples/k8s/sweep-job.yaml
#   kubectl wait --for=condition=complete --timeout=2h job/beerpong-sweep
#   kubectl apply -f examples/k8s/merge-job.yaml
apiVersion: batch/v1
kind: Job
metadata:
  name: beerpong-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: sweep
          image: beerpong:latest
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec beerpong sweep --episodes 200 --jobs 2
              --shard auto --shards 4 --resume
              --out /results/shard-$JOB_COMPLETION_INDEX.jsonl
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: beerpong-results
