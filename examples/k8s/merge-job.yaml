# Merges the shards of sweep-job.yaml once it is complete: the summary
# (fails, naming them, if episodes are missing or come twice) in the log
# and in /results/summary.json, the report in /results/report/.
#   kubectl apply -f examples/k8s/merge-job.yaml
#   kubectl logs job/beerpong-merge
apiVersion: batch/v1
kind: Job
metadata:
  name: beerpong-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: beerpong:latest
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - >-
              beerpong summarize /results/shard-*.jsonl --json > /results/summary.json &&
              beerpong summarize /results/shard-*.jsonl &&
              beerpong report /results/shard-*.jsonl --out /results/report
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: beerpong-results
