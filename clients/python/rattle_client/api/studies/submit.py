from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.study import Study
from ...models.study_request_type_0 import StudyRequestType0
from ...models.study_request_type_1 import StudyRequestType1
from ...types import Response


def _get_kwargs(
    *,
    body: StudyRequestType0 | StudyRequestType1,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/api/v1/studies",
    }

    if isinstance(body, StudyRequestType0):
        _kwargs["json"] = body.to_dict()
    else:
        _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | Study | None:
    if response.status_code == 202:
        response_202 = Study.from_dict(response.json())

        return response_202

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 408:
        response_408 = Problem.from_dict(response.json())

        return response_408

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Problem | Study]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: StudyRequestType0 | StudyRequestType1,
) -> Response[Problem | Study]:
    """Submits a study: every member is validated, then the study and its members (each a
    simulation job, or an earlier job of the same configuration) are stored before the
    answer.

    Args:
        body (StudyRequestType0 | StudyRequestType1): A study: a grid (the product of each
            parameter's values) or a Monte Carlo sample, of `base` with the parameters' fields set
            (docs/studies.md).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Study]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: StudyRequestType0 | StudyRequestType1,
) -> Problem | Study | None:
    """Submits a study: every member is validated, then the study and its members (each a
    simulation job, or an earlier job of the same configuration) are stored before the
    answer.

    Args:
        body (StudyRequestType0 | StudyRequestType1): A study: a grid (the product of each
            parameter's values) or a Monte Carlo sample, of `base` with the parameters' fields set
            (docs/studies.md).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Study
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: StudyRequestType0 | StudyRequestType1,
) -> Response[Problem | Study]:
    """Submits a study: every member is validated, then the study and its members (each a
    simulation job, or an earlier job of the same configuration) are stored before the
    answer.

    Args:
        body (StudyRequestType0 | StudyRequestType1): A study: a grid (the product of each
            parameter's values) or a Monte Carlo sample, of `base` with the parameters' fields set
            (docs/studies.md).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Study]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: StudyRequestType0 | StudyRequestType1,
) -> Problem | Study | None:
    """Submits a study: every member is validated, then the study and its members (each a
    simulation job, or an earlier job of the same configuration) are stored before the
    answer.

    Args:
        body (StudyRequestType0 | StudyRequestType1): A study: a grid (the product of each
            parameter's values) or a Monte Carlo sample, of `base` with the parameters' fields set
            (docs/studies.md).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Study
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
