description: OpenAI chat completions with the paper's model; the key is read from $OPENAI_API_KEY
plugin: openai
options:
  base_url: https://api.openai.com/v1
  model: gpt-4o-mini-2024-07-18
  temperature: 0.0
  api_key_env: OPENAI_API_KEY
