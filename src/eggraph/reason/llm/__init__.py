"""LLM reasoning over OpenAI-compatible servers: client, structured output, planner, answerer."""
